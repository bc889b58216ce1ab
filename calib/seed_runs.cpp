#include "calib/seed_runs.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

#include "calib/recorded_simulation.hpp"
#include "calib/run_database.hpp"

namespace ugm {

std::vector<SeedPair> fit_seed_pairs(int seeds) {
  std::vector<SeedPair> pairs;
  for (int k = 1; k <= seeds; ++k) pairs.push_back({static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(k)});
  return pairs;
}

SeedRuns simulate_seed_pairs(const RunPlace& database, const Experiment& experiment, const ModelParameters& parameters,
                             const std::vector<SeedPair>& pairs, const RunOptions& run, int parallel_seeds,
                             const std::function<void(const std::string&)>& finished) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int count = static_cast<int>(pairs.size());
  SeedRuns out;
  std::mutex say;
  int landed = 0;
  out.runs.resize(pairs.size());
  out.run_ids.resize(out.runs.size());
  std::vector<char> reused(out.runs.size(), 0);
  auto options_for = [&](int k) {
    RunOptions o = run;
    o.packing_seed = pairs[static_cast<std::size_t>(k)].packing;
    o.strength_seed = pairs[static_cast<std::size_t>(k)].strength;
    return o;
  };
  auto tell = [&](const RunOptions& o, const RecordedRun& r) {
    if (!finished) return;
    const std::lock_guard<std::mutex> lock(say);
    char line[200];
    std::snprintf(line, sizeof line, "  seed (%llu, %llu) %s, %d of %d: Bg %.2f %%, %.2f mm at Pmax, %.0f s",
                  static_cast<unsigned long long>(o.packing_seed), static_cast<unsigned long long>(o.strength_seed),
                  r.reused ? "from the database" : "simulated", ++landed, count, r.result.bg_percent,
                  1e3 * r.result.compression.compression_at_peak_m, r.reused ? 0.0 : r.result.wall_s);
    finished(line);
  };
  // Recorded runs are read first, so that the cores are shared among the runs still to simulate
  // alone: a lone missing seed runs on every core, not on its share of K.
  std::vector<int> missing;
  {
    RunDatabase db(database.file);
    for (int k = 0; k < count; ++k) {
      const RunOptions o = options_for(k);
      if (const auto id = db.find_done(simulation_key(experiment, parameters, o))) {
        RecordedRun r{db.load_result(*id), *id, true};
        tell(o, r);
        out.runs[k] = std::move(r.result);
        out.run_ids[k] = *id;
        reused[k] = 1;
      } else {
        missing.push_back(k);
      }
    }
  }
  const int to_simulate = static_cast<int>(missing.size());
  if (database.farm && to_simulate > 0) {
    // The worker ranks simulate, side by side: a study's --threads (parallel_seeds), when given, is
    // each one's thread count, else each takes its share of its own node's free cores.
    std::vector<FarmTask> tasks;
    for (int k : missing) {
      tasks.push_back({&experiment, &parameters, options_for(k)});
      if (parallel_seeds > 0) tasks.back().options.threads = parallel_seeds;
    }
    RunDatabase db(database.file);
    const std::vector<RecordedRun> landed = database.farm->simulate(db, tasks, [&](std::size_t j, const RecordedRun& r) {
      tell(tasks[j].options, r);
    });
    for (std::size_t j = 0; j < landed.size(); ++j) {
      const auto k = static_cast<std::size_t>(missing[j]);
      out.runs[k] = landed[j].result;
      out.run_ids[k] = landed[j].run_id;
      reused[k] = landed[j].reused;
    }
    for (char r : reused) (r ? out.reused : out.simulated) += 1;
    return out;
  }
  const int wanted = parallel_seeds > 0 ? parallel_seeds : std::min(cores, count);
  const int parallel = std::max(1, std::min(wanted, to_simulate));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(parallel));
  std::vector<std::thread> workers;
  for (int w = 0; w < parallel && to_simulate > 0; ++w)
    workers.emplace_back([&, w] {
      try {
        RunDatabase db(database.file);
        for (int j = w; j < to_simulate; j += parallel) {
          const int k = missing[static_cast<std::size_t>(j)];
          RunOptions o = options_for(k);
          o.threads = std::max(1, cores / parallel);
          RecordedRun r = simulate_recorded(db, experiment, parameters, o);
          tell(o, r);
          out.runs[k] = std::move(r.result);
          out.run_ids[k] = r.run_id;
          reused[k] = r.reused;
        }
      } catch (...) {
        errors[static_cast<std::size_t>(w)] = std::current_exception();
      }
    });
  for (auto& t : workers) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  for (char r : reused) (r ? out.reused : out.simulated) += 1;
  return out;
}

}  // namespace ugm
