#include "calib/run_pool.hpp"

#include <algorithm>
#include <atomic>
#include <limits>
#include <memory>
#include <map>
#include <mutex>
#include <numeric>
#include <thread>

#include "calib/run_database.hpp"
#include "calib/run_queries.hpp"

namespace ugm {

void PoolOutcome::rethrow_first_failure() const {
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

std::vector<std::size_t> longest_first(const std::vector<std::optional<double>>& typical_wall_s) {
  std::vector<std::size_t> order(typical_wall_s.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto cost = [&](std::size_t i) { return typical_wall_s[i] ? *typical_wall_s[i] : std::numeric_limits<double>::infinity(); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
  return order;
}

PoolOutcome simulate_pooled(const RunPlace& database, const std::vector<PoolTask>& tasks, int parallel_runs,
                            const std::function<void(std::size_t, const RecordedRun&)>& landed) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  PoolOutcome out;
  out.runs.resize(tasks.size());
  out.errors.resize(tasks.size());
  std::mutex say;
  auto tell = [&](std::size_t i, const RecordedRun& r) {
    if (!landed) return;
    const std::lock_guard<std::mutex> lock(say);
    landed(i, r);
  };
  // Recorded runs are read first, so that the cores are shared among the runs still to simulate
  // alone: a lone missing run takes every core, not its share of the batch.
  std::vector<std::size_t> missing;
  std::vector<std::optional<double>> typical;
  {
    RunDatabase db(database.file);
    std::map<std::string, std::optional<double>> wall_of;  // per experiment, asked once
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const PoolTask& t = tasks[i];
      if (const auto id = db.find_done(simulation_key(*t.experiment, *t.parameters, t.options))) {
        out.runs[i] = RecordedRun{db.load_result(*id), *id, true};
        ++out.reused;
        tell(i, *out.runs[i]);
        continue;
      }
      missing.push_back(i);
      auto [at, fresh] = wall_of.try_emplace(t.experiment->id);
      if (fresh) at->second = typical_wall_s(db, t.experiment->id);
      typical.push_back(at->second);
    }
  }
  if (missing.empty()) return out;
  std::vector<std::size_t> order;
  for (std::size_t j : longest_first(typical)) order.push_back(missing[j]);

  if (database.farm) {
    std::vector<FarmTask> farm_tasks;
    for (std::size_t i : order) {
      farm_tasks.push_back({tasks[i].experiment, tasks[i].parameters, tasks[i].options});
      if (parallel_runs > 0) farm_tasks.back().options.threads = parallel_runs;
    }
    RunDatabase db(database.file);
    const std::vector<RecordedRun> runs = database.farm->simulate(db, farm_tasks, [&](std::size_t j, const RecordedRun& r) { tell(order[j], r); });
    for (std::size_t j = 0; j < runs.size(); ++j) {
      out.runs[order[j]] = runs[j];
      ++(runs[j].reused ? out.reused : out.simulated);
    }
    return out;
  }

  const int wanted = parallel_runs > 0 ? parallel_runs : cores;
  const int parallel = std::max(1, std::min<int>(wanted, static_cast<int>(order.size())));
  const int threads_each = std::max(1, cores / parallel);
  std::atomic<std::size_t> next{0};
  std::vector<std::unique_ptr<RunDatabase>> connections;  // one each, opened here so that a bad file throws here
  for (int w = 0; w < parallel; ++w) connections.push_back(std::make_unique<RunDatabase>(database.file));
  std::vector<std::thread> workers;
  for (int w = 0; w < parallel; ++w)
    workers.emplace_back([&, w] {
      RunDatabase& db = *connections[static_cast<std::size_t>(w)];
      for (std::size_t j = next++; j < order.size(); j = next++) {
        const std::size_t i = order[j];
        RunOptions o = tasks[i].options;
        o.threads = threads_each;
        try {
          out.runs[i] = simulate_recorded(db, *tasks[i].experiment, *tasks[i].parameters, o);
          tell(i, *out.runs[i]);
        } catch (...) {
          out.errors[i] = std::current_exception();  // recorded as failed by simulate_recorded
        }
      }
    });
  for (std::thread& t : workers) t.join();
  for (std::size_t i : order) ++(out.errors[i] ? out.failed : (out.runs[i]->reused ? out.reused : out.simulated));
  return out;
}

}  // namespace ugm
