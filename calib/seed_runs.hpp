#pragma once
// The simulated specimens of one parameter point: a list of (packing, strength) seed pairs, each
// run reused from the run database when recorded and simulated otherwise, in parallel threads
// (each with its own database connection). The fit, the validation, the scatter studies and the
// diagnosis all take their runs from here.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "calib/run_farm.hpp"
#include "io/simulation.hpp"

namespace ugm {

struct SeedPair {
  std::uint64_t packing, strength;
};

struct SeedRuns {
  std::vector<RunResult> runs;         // in the order of the pairs
  std::vector<std::int64_t> run_ids;   // their rows in the run database
  int simulated = 0, reused = 0;
};

// The fit's common random numbers: (k, k), k = 1..K.
std::vector<SeedPair> fit_seed_pairs(int seeds);

// Through one queue (run_pool.hpp). parallel_seeds 0: as many at once as there are cores (or pairs
// to simulate, if fewer); the cores are shared among the runs still to simulate, which does not
// change a result (decision 19). A failed run is thrown once every other run has landed.
// `finished`, when given, hears of each run as it lands (from the worker threads, one at a time).
// With a farm (database.farm, under mpirun) its ranks simulate the runs missing, parallel_seeds
// being each rank's thread count when above 0.
SeedRuns simulate_seed_pairs(const RunPlace& database, const Experiment& experiment, const ModelParameters& parameters,
                             const std::vector<SeedPair>& pairs, const RunOptions& run, int parallel_seeds = 0,
                             const std::function<void(const std::string&)>& finished = {});

// The same pairs of several experiments at one parameter point, all through one queue (a joint
// objective's point), per experiment in the order given.
std::vector<SeedRuns> simulate_seed_pairs(const RunPlace& database, const std::vector<Experiment>& experiments,
                                          const ModelParameters& parameters, const std::vector<SeedPair>& pairs, const RunOptions& run,
                                          int parallel_seeds = 0);

}  // namespace ugm
