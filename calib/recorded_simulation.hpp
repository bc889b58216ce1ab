#pragma once
// Simulation through the run database: a run whose simulation key matches a `done` run is answered
// from the record (bit-identical to simulating again); otherwise it is recorded as `running`,
// simulated, and recorded as `done` with its outputs or `failed` with the error.

#include <cstdint>

#include "calib/run_database.hpp"

namespace ugm {

struct RecordedRun {
  RunResult result;
  std::int64_t run_id = 0;
  bool reused = false;
};

// The second half of simulate_recorded, for a run begun with db.begin_run and simulated elsewhere
// (an MPI worker rank): records `result` as done, or as failed when it is not quasi-static (and
// throws, naming the run), exactly as a run simulated here would be.
RecordedRun record_simulated(RunDatabase& db, std::int64_t run_id, RunResult result, const RunOptions& options);

RecordedRun simulate_recorded(RunDatabase& db, const Experiment& experiment, const ModelParameters& parameters,
                              const RunOptions& options, const SimulationHooks& hooks = {}, bool fresh = false);

}  // namespace ugm
