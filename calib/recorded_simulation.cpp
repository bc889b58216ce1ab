#include "calib/recorded_simulation.hpp"

#include <omp.h>

#include <stdexcept>

#include "core/number_text.hpp"

namespace ugm {

RecordedRun record_simulated(RunDatabase& db, std::int64_t id, RunResult result, const RunOptions& options) {
  // A result that is not quasi-static is not a measurement of the model: recorded as failed, so no
  // later call reuses it.
  if (result.compression.max_inertial_number > max_quasi_static_inertial_number) {
    // Four digits: a value just above the limit must not read as the limit itself ("0.001, above 0.001").
    const std::string diagnosis = "not quasi-static: the largest inertial number after the preload is " +
                                  number_text(result.compression.max_inertial_number, 4) + ", above " +
                                  number_text(max_quasi_static_inertial_number) +
                                  (options.speed_mm_per_s ? " (head speed " + number_text(*options.speed_mm_per_s) +
                                                                " mm/s; a lower --speed-mm-per-s, or none, lets the head speed follow the inertial number)"
                                                          : std::string(" (the head speed control did not hold it)"));
    db.fail_run(id, diagnosis);
    throw std::runtime_error("run " + std::to_string(id) + " recorded as failed: " + diagnosis);
  }
  db.finish_run(id, result);
  return {std::move(result), id, false};
}

RecordedRun simulate_recorded(RunDatabase& db, const Experiment& experiment, const ModelParameters& parameters,
                              const RunOptions& options, const SimulationHooks& hooks, bool fresh) {
  parameters.validate();
  options.validate();  // before a row is written: a bad option is the caller's error, not a failed run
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
  return record_simulated(db, id, std::move(result), options);
}

}  // namespace ugm
