// The thread tuner's decisions on made-up step times: it keeps the team where the team is faster,
// falls back to one thread beside a busy process, follows a change of load, gives up a team that a
// lucky probe chose, and is not misled by the settling time of a probe or a neighbour-list
// rebuild. No clock.

#include <catch2/catch.hpp>

#include <functional>

#include "core/thread_tuner.hpp"

namespace {

// Steps the tuner through `steps` steps, each taking `time(threads)`; returns the share of them
// that used more than one thread.
double team_share(ugm::ThreadTuner& tuner, int steps, const std::function<double(int)>& time) {
  int team_steps = 0;
  for (int k = 0; k < steps; ++k) {
    team_steps += tuner.threads_for_next_step() > 1;
    tuner.step_took(time(tuner.threads_for_next_step()));
  }
  return double(team_steps) / steps;
}

const auto idle = [](int threads) { return threads == 1 ? 1.0e-3 : 0.6e-3; };  // the team 1.7x faster
const auto busy = [](int threads) { return threads == 1 ? 1.0e-3 : 1.8e-3; };  // the team stalls

}  // namespace

TEST_CASE("one thread given: nothing to choose", "[threads]") {
  ugm::ThreadTuner tuner(1);
  CHECK(team_share(tuner, 5000, busy) == 0.0);
  CHECK(tuner.threads_for_next_step() == 1);
  CHECK(tuner.decisions() == 0);
}

TEST_CASE("the team is kept where it is faster, and given up beside a busy process", "[threads]") {
  ugm::ThreadTuner on_idle(2);
  const double idle_share = team_share(on_idle, 20000, idle);
  CHECK(on_idle.decisions() >= 3);
  CHECK(on_idle.chose_one() == 0);
  // The one-thread probes, 50 ms in each 2 s of team steps (0.6 ms each): about 1 step in 40.
  CHECK(idle_share > 0.95);
  CHECK(idle_share < 1.0);

  ugm::ThreadTuner on_busy(2);
  const double busy_share = team_share(on_busy, 20000, busy);
  CHECK(on_busy.decisions() >= 3);
  CHECK(on_busy.chose_one() == on_busy.decisions());
  CHECK(busy_share > 0.0);  // it goes on probing the team
  CHECK(busy_share < 0.05);
}

TEST_CASE("a change of load is followed within a few periods, both ways", "[threads]") {
  ugm::ThreadTuner tuner(4);
  REQUIRE(team_share(tuner, 10000, idle) > 0.95);
  team_share(tuner, 10000, busy);  // the load comes: a few periods to follow it
  CHECK(team_share(tuner, 10000, busy) < 0.05);
  team_share(tuner, 10000, idle);  // and goes
  CHECK(team_share(tuner, 10000, idle) > 0.95);
}

TEST_CASE("a probe's settling time and rebuild steps do not decide it", "[threads]") {
  ugm::ThreadTunerTiming timing;
  timing.probe_s = 0.01, timing.settle_s = 0.005, timing.period_s = 0.5, timing.min_probe_steps = 4;
  ugm::ThreadTuner tuner(2, timing);
  double team_probe_s = 0.0;
  int team_probe_steps = 0;
  while (tuner.decisions() == 0) {
    const int threads = tuner.threads_for_next_step();
    double t = idle(threads);
    bool rebuild = false;
    if (threads == 2) {
      ++team_probe_steps;
      // The team's first 5 ms (a waking worker: 50x slower) and its 20th step (a rebuild) would
      // make it look slower than one thread; neither is counted.
      if (team_probe_s < timing.settle_s) t *= 50;
      if (team_probe_steps == 20) t *= 50, rebuild = true;
      team_probe_s += t;
    }
    tuner.step_took(t, rebuild);
    REQUIRE(team_probe_steps < 1000);
  }
  CHECK(tuner.chose_one() == 0);
  CHECK(tuner.threads_for_next_step() == 2);
}

TEST_CASE("a tuner with a probe of no time is refused", "[threads]") {
  ugm::ThreadTunerTiming timing;
  timing.probe_s = 0.0;
  CHECK_THROWS_AS(ugm::ThreadTuner(2, timing), std::invalid_argument);
  timing.probe_s = 0.03, timing.min_probe_steps = 0;
  CHECK_THROWS_AS(ugm::ThreadTuner(2, timing), std::invalid_argument);
}

TEST_CASE("a team that a lucky probe chose is given up as soon as its steps run slower than one thread", "[threads]") {
  // Beside a busy process the team stalls, except in its probes, which run clear of the stalls by
  // chance: without the watch the team would keep every period it won.
  ugm::ThreadTuner tuner(2);
  bool in_probe = true;
  int team_steps_between_probes = 0, steps_between_probes = 0;
  for (int k = 0; k < 40000; ++k) {
    const int threads = tuner.threads_for_next_step();
    const int decisions_before = tuner.decisions();
    const double lucky_team = 0.6e-3, stalled_team = 1.8e-3, one = 1.0e-3;
    tuner.step_took(threads == 1 ? one : in_probe ? lucky_team : stalled_team);
    if (!in_probe) {
      ++steps_between_probes;
      team_steps_between_probes += threads > 1;
    }
    if (tuner.decisions() > decisions_before) in_probe = false;  // a probe ended: the run phase
    if (threads == 1 && tuner.threads_for_next_step() > 1) in_probe = true;  // the next probe's team half
  }
  CHECK(tuner.decisions() >= 10);
  CHECK(tuner.gave_up_team() >= 1);
  CHECK(tuner.gave_up_team() + tuner.chose_one() >= tuner.decisions() - 1);  // each period: one thread chosen, or the team given up
  // Each watch needs 8 steps and 30 ms of the stalled team: under 3 % of the steps between probes.
  CHECK(double(team_steps_between_probes) / steps_between_probes < 0.03);
}
