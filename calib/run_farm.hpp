#pragma once
// Where a study's runs are recorded and who simulates the ones the record lacks. By default the
// threads of this process do (calib/seed_runs.cpp); under `mpirun` the worker ranks of a RunFarm
// do (calib/mpi_run_farm.hpp), and rank 0 records their results exactly as it records its own.
// The farm is passed down with the database's file, never kept in a global.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <vector>

#include "calib/recorded_simulation.hpp"

namespace ugm {

// One simulation a farm is asked for: none of them is recorded as done yet.
struct FarmTask {
  const Experiment* experiment;
  const ModelParameters* parameters;
  RunOptions options;          // threads 0: the worker's share of its node's free cores
};

class RunFarm {
 public:
  virtual ~RunFarm() = default;
  // Simulates every task and records each in `db` as simulate_recorded would (a `running` row
  // first, then `done` or `failed`); `landed` hears each task's index and run as it lands. A run
  // that fails is recorded as failed and its error thrown once the runs in flight have landed.
  virtual std::vector<RecordedRun> simulate(RunDatabase& db, const std::vector<FarmTask>& tasks,
                                            const std::function<void(std::size_t, const RecordedRun&)>& landed) = 0;
};

// The run database's file, and the farm that simulates for it (none: this process's threads).
// Converts from a path, so a caller without a farm passes the file alone.
struct RunPlace {
  std::filesystem::path file;
  RunFarm* farm = nullptr;

  RunPlace(std::filesystem::path database_file, RunFarm* run_farm = nullptr) : file(std::move(database_file)), farm(run_farm) {}
  RunPlace(const char* database_file) : file(database_file) {}
  RunPlace(const std::string& database_file) : file(database_file) {}
};

}  // namespace ugm
