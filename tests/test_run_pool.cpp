// Runs of several experiments and parameter points through one queue (calib/run_pool.hpp): each
// lands once, equals the same simulation run alone bit for bit, a failed run (too fast to be
// quasi-static) stops none of the others, and a second call reads every done run back.

#include <catch2/catch.hpp>

#include <set>

#include "calib/run_pool.hpp"
#include "tests/test_paths.hpp"

namespace fs = std::filesystem;

TEST_CASE("the run queue starts the longest expected runs first, unknown ones before all, ties in the given order", "[run pool]") {
  const std::vector<std::optional<double>> walls{30.0, std::nullopt, 100.0, 30.0, 5.0};
  CHECK(ugm::longest_first(walls) == std::vector<std::size_t>{1, 2, 0, 3, 4});
  CHECK(ugm::longest_first({}).empty());
}

TEST_CASE("runs of two experiments and two points through one queue equal runs alone, and a failed one stops no other", "[run pool][simulation]") {
  const fs::path dir = ugm::test::scratch("run_pool");
  const ugm::Experiment equal = ugm::load_experiment((ugm::test::fixtures / "mini_equal").string());
  const ugm::Experiment graded = ugm::load_experiment((ugm::test::fixtures / "mini_graded").string());
  ugm::ModelParameters base, weaker = base;
  weaker.set("sigma_w_MPa", 0.8 * base.value("sigma_w_MPa"));
  ugm::RunOptions run;
  run.cache_dir = dir / "cache";
  std::vector<ugm::PoolTask> tasks;
  for (const ugm::Experiment* e : {&equal, &graded})
    for (const ugm::ModelParameters* p : {&base, &weaker})
      for (std::uint64_t seed : {1u, 2u}) {
        ugm::RunOptions o = run;
        o.packing_seed = o.strength_seed = seed;
        tasks.push_back({e, p, o});
      }
  ugm::RunOptions too_fast = run;
  too_fast.speed_mm_per_s = 1000.0;  // not quasi-static: recorded as failed
  tasks.insert(tasks.begin() + 3, ugm::PoolTask{&equal, &base, too_fast});
  const std::size_t failing = 3;

  std::multiset<std::size_t> heard;
  const ugm::PoolOutcome first = ugm::simulate_pooled(dir / "runs.sqlite", tasks, 2, [&](std::size_t i, const ugm::RecordedRun&) { heard.insert(i); });
  CHECK(first.failed == 1);
  CHECK(first.simulated == 8);
  CHECK(first.reused == 0);
  REQUIRE(first.errors[failing]);
  CHECK_FALSE(first.runs[failing]);
  CHECK_THROWS_WITH(first.rethrow_first_failure(), Catch::Contains("not quasi-static"));
  CHECK(heard.size() == 8);
  CHECK(heard.count(failing) == 0);
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (i == failing) continue;
    INFO("task " << i);
    CHECK(heard.count(i) == 1);
    REQUIRE(first.runs[i]);
    CHECK_FALSE(first.errors[i]);
    // The same simulation alone, outside any queue and database: bit for bit.
    ugm::RunOptions alone = tasks[i].options;
    alone.threads = 1;
    const ugm::RunResult r = ugm::simulate(*tasks[i].experiment, *tasks[i].parameters, alone);
    CHECK(r.bg_percent == first.runs[i]->result.bg_percent);
    CHECK(r.compression.peak_force_N == first.runs[i]->result.compression.peak_force_N);
    CHECK(r.compression.steps == first.runs[i]->result.compression.steps);
  }

  // Asked again: every done run read back, the failed one simulated (and failing) again.
  const ugm::PoolOutcome second = ugm::simulate_pooled(dir / "runs.sqlite", tasks, 2);
  CHECK(second.reused == 8);
  CHECK(second.simulated == 0);
  CHECK(second.failed == 1);
  for (std::size_t i = 0; i < tasks.size(); ++i)
    if (i != failing) CHECK(second.runs[i]->run_id == first.runs[i]->run_id);
}
