#include "calib/seed_runs.hpp"

#include <cstdio>

#include "calib/run_pool.hpp"

namespace ugm {

std::vector<SeedPair> fit_seed_pairs(int seeds) {
  std::vector<SeedPair> pairs;
  for (int k = 1; k <= seeds; ++k) pairs.push_back({static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(k)});
  return pairs;
}

SeedRuns simulate_seed_pairs(const RunPlace& database, const Experiment& experiment, const ModelParameters& parameters,
                             const std::vector<SeedPair>& pairs, const RunOptions& run, int parallel_seeds,
                             const std::function<void(const std::string&)>& finished) {
  std::vector<PoolTask> tasks;
  for (const SeedPair& pair : pairs) {
    RunOptions o = run;
    o.packing_seed = pair.packing;
    o.strength_seed = pair.strength;
    tasks.push_back({&experiment, &parameters, o});
  }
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
  SeedRuns out;
  for (const std::optional<RecordedRun>& r : pooled.runs) {
    out.runs.push_back(r->result);
    out.run_ids.push_back(r->run_id);
  }
  out.simulated = pooled.simulated;
  out.reused = pooled.reused;
  return out;
}

}  // namespace ugm
