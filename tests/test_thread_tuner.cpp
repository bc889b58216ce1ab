// The thread tuner's decisions on made-up step times: it keeps the team where the team is faster,
// falls back to one thread beside a busy process, follows a change of load, and is not misled by
// the settling steps of a probe or a neighbour-list rebuild. No clock.

#include <catch2/catch.hpp>

#include <functional>

#include "core/thread_tuner.hpp"

namespace {

// Steps the tuner through `steps` steps, each taking `time(threads)`; returns the threads of the
// next step. A period is 1000 steps and starts with a probe of one thread (35 steps).
int run(ugm::ThreadTuner& tuner, int steps, const std::function<double(int)>& time) {
  for (int k = 0; k < steps; ++k) tuner.step_took(time(tuner.threads_for_next_step()));
  return tuner.threads_for_next_step();
}

const auto idle = [](int threads) { return threads == 1 ? 1.0e-3 : 0.6e-3; };  // the team 1.7x faster
const auto busy = [](int threads) { return threads == 1 ? 1.0e-3 : 1.8e-3; };  // the team stalls

}  // namespace

TEST_CASE("one thread given: nothing to choose", "[threads]") {
  ugm::ThreadTuner tuner(1);
  CHECK(run(tuner, 5000, busy) == 1);
  CHECK(tuner.decisions() == 0);
}

TEST_CASE("the team is kept where it is faster, and given up beside a busy process", "[threads]") {
  ugm::ThreadTuner on_idle(2, 32, 1000, 3);
  CHECK(run(on_idle, 5500, idle) == 2);  // mid-period: the choice, not a probe
  CHECK(on_idle.decisions() == 6);
  CHECK(on_idle.chose_one() == 0);

  ugm::ThreadTuner on_busy(2, 32, 1000, 3);
  CHECK(run(on_busy, 5000, busy) == 1);
  CHECK(on_busy.chose_one() == on_busy.decisions());
  // Between probes it runs the choice: of 1000 steps, the 35 of the team's probe use the team.
  int team_steps = 0;
  for (int k = 0; k < 1000; ++k) {
    team_steps += on_busy.threads_for_next_step() == 2;
    on_busy.step_took(busy(on_busy.threads_for_next_step()));
  }
  CHECK(team_steps == 35);
}

TEST_CASE("a change of load is followed within a few periods, both ways", "[threads]") {
  ugm::ThreadTuner tuner(4, 32, 1000, 3);
  REQUIRE(run(tuner, 4500, idle) == 4);  // each count ends mid-period
  CHECK(run(tuner, 4000, busy) == 1);
  CHECK(run(tuner, 4000, idle) == 4);
}

TEST_CASE("a probe's settling steps and rebuild steps do not decide it", "[threads]") {
  ugm::ThreadTuner tuner(2, 8, 100, 2);
  int step_in_team_probe = 0;
  for (int k = 0; k < 100; ++k) {
    const int threads = tuner.threads_for_next_step();
    const bool in_team_probe = threads == 2 && tuner.decisions() == 0;
    step_in_team_probe += in_team_probe;
    // The team's first two steps (a waking worker) and one rebuild step take 100x: left out.
    const bool settling = in_team_probe && step_in_team_probe <= 2;
    const bool rebuild = in_team_probe && step_in_team_probe == 5;
    tuner.step_took(settling || rebuild ? 100 * idle(threads) : idle(threads), rebuild);
    if (tuner.decisions() == 1) break;
  }
  REQUIRE(tuner.decisions() == 1);
  CHECK(tuner.threads_for_next_step() == 2);
}

TEST_CASE("a tuner whose period cannot hold its probes is refused", "[threads]") {
  CHECK_THROWS_AS(ugm::ThreadTuner(2, 32, 60, 3), std::invalid_argument);
  CHECK_THROWS_AS(ugm::ThreadTuner(2, 0, 1000, 3), std::invalid_argument);
  CHECK_NOTHROW(ugm::ThreadTuner(2, 32, 70, 3));
}
