#include "calib/seed_runs.hpp"

#include <cstdio>

#include "calib/run_pool.hpp"

namespace ugm {

std::vector<SeedPair> fit_seed_pairs(int seeds) {
  std::vector<SeedPair> pairs;
  for (int k = 1; k <= seeds; ++k) pairs.push_back({static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(k)});
  return pairs;
}

namespace {

std::vector<PoolTask> pair_tasks(const Experiment& experiment, const ModelParameters& parameters, const std::vector<SeedPair>& pairs,
                                 const RunOptions& run) {
  std::vector<PoolTask> tasks;
  for (const SeedPair& pair : pairs) {
    RunOptions o = run;
    o.packing_seed = pair.packing;
    o.strength_seed = pair.strength;
    tasks.push_back({&experiment, &parameters, o});
  }
  return tasks;
}

// Tasks [from, from + count) of a pool that has landed without a failure.
SeedRuns seed_runs_of(const PoolOutcome& pooled, std::size_t from, std::size_t count) {
  SeedRuns out;
  for (std::size_t i = from; i < from + count; ++i) {
    const RecordedRun& r = *pooled.runs[i];
    out.runs.push_back(r.result);
    out.run_ids.push_back(r.run_id);
    ++(r.reused ? out.reused : out.simulated);
  }
  return out;
}

}  // namespace

SeedRuns simulate_seed_pairs(const RunPlace& database, const Experiment& experiment, const ModelParameters& parameters,
                             const std::vector<SeedPair>& pairs, const RunOptions& run, int parallel_seeds,
                             const std::function<void(const std::string&)>& finished) {
  const std::vector<PoolTask> tasks = pair_tasks(experiment, parameters, pairs, run);
  int landed = 0;
  const PoolOutcome pooled = simulate_pooled(database, tasks, parallel_seeds, [&](std::size_t i, const RecordedRun& r) {
    if (!finished) return;
    char line[200];
    std::snprintf(line, sizeof line, "  seed (%llu, %llu) %s, %d of %zu: Bg %.2f %%, %.2f mm at Pmax, %.0f s",
                  static_cast<unsigned long long>(pairs[i].packing), static_cast<unsigned long long>(pairs[i].strength),
                  r.reused ? "from the database" : "simulated", ++landed, pairs.size(), r.result.bg_percent,
                  1e3 * r.result.compression.compression_at_peak_m, r.reused ? 0.0 : r.result.wall_s);
    finished(line);
  });
  pooled.rethrow_first_failure();  // every other run has landed, recorded, by then
  return seed_runs_of(pooled, 0, tasks.size());
}

std::vector<SeedRuns> simulate_seed_pairs(const RunPlace& database, const std::vector<Experiment>& experiments,
                                          const ModelParameters& parameters, const std::vector<SeedPair>& pairs, const RunOptions& run,
                                          int parallel_seeds) {
  std::vector<PoolTask> tasks;
  for (const Experiment& e : experiments) {
    const std::vector<PoolTask> of_one = pair_tasks(e, parameters, pairs, run);
    tasks.insert(tasks.end(), of_one.begin(), of_one.end());
  }
  const PoolOutcome pooled = simulate_pooled(database, tasks, parallel_seeds);
  pooled.rethrow_first_failure();
  std::vector<SeedRuns> out;
  for (std::size_t e = 0; e < experiments.size(); ++e) out.push_back(seed_runs_of(pooled, e * pairs.size(), pairs.size()));
  return out;
}

}  // namespace ugm
