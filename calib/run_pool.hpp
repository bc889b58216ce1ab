#pragma once
// Many runs through one queue: a study that knows its runs before it starts (the diagnosis's
// screening points, every experiment of a joint objective) hands them over at once, and the
// runs are simulated side by side, the longest expected first, each worker taking the next one
// as it comes free. A batch per point and experiment instead waits for its slowest seed while
// a core stands idle: on the four shipped experiments the two dense seeds of one point took
// 159 s and 290 s side by side, so half the shorter run's core time was lost at every point.
//
// Which core runs which run never changes a result (decision 19): the order is a matter of time.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "calib/recorded_simulation.hpp"
#include "calib/run_farm.hpp"

namespace ugm {

struct PoolTask {
  const Experiment* experiment;
  const ModelParameters* parameters;
  RunOptions options;  // its seeds; the pool gives it its share of the cores
};

struct PoolOutcome {
  std::vector<std::optional<RecordedRun>> runs;  // per task; empty where it failed
  std::vector<std::exception_ptr> errors;        // per task; set where it failed (recorded so in the database)
  int simulated = 0, reused = 0, failed = 0;
  // The first failure in task order, rethrown (for callers that need every run).
  void rethrow_first_failure() const;
};

// Recorded runs are read first; the rest are simulated `parallel_runs` at a time (0: one per core,
// or fewer when fewer are missing), each on cores / parallel_runs threads. A failed run does not
// stop the others: each lands, recorded as done or failed. `landed` hears each task's index and
// run as it lands (recorded ones first), one at a time. With a farm (database.farm, under mpirun)
// its ranks simulate the missing runs, `parallel_runs` being each rank's thread count when above 0,
// and a failure is thrown once the farm's runs in flight have landed. The tasks are expected to be
// distinct simulations (every caller's are: distinct seed pairs, distinct points); two tasks of one
// simulation key, both missing, would both be simulated.
PoolOutcome simulate_pooled(const RunPlace& database, const std::vector<PoolTask>& tasks, int parallel_runs = 0,
                            const std::function<void(std::size_t, const RecordedRun&)>& landed = {});

// The order in which the missing runs are started: by the typical recorded wall time of their
// experiment, longest first (experiments with none recorded first of all: they may be the longest),
// the given order kept among equals. `typical_wall_s` is per task.
std::vector<std::size_t> longest_first(const std::vector<std::optional<double>>& typical_wall_s);

}  // namespace ugm
