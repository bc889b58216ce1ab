#include "calib/recorded_simulation.hpp"

#include <omp.h>

namespace ugm {

RecordedRun simulate_recorded(RunDatabase& db, const Experiment& experiment, const ModelParameters& parameters,
                              const RunOptions& options, const SimulationHooks& hooks, bool fresh) {
  parameters.validate();
  const std::string key = simulation_key(experiment, parameters, options);
  if (!fresh)
    if (const auto id = db.find_done(key)) return {db.load_result(*id), *id, true};
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  const std::int64_t id = db.begin_run(experiment, parameters, options, key, threads);
  RunResult result;
  try {
    result = simulate(experiment, parameters, options, hooks);
  } catch (const std::exception& error) {
    db.fail_run(id, error.what());
    throw;
  }
  db.finish_run(id, result);
  return {std::move(result), id, false};
}

}  // namespace ugm
