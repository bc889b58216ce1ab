#include "core/thread_tuner.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ugm {

ThreadTuner::ThreadTuner(int team, const ThreadTunerTiming& timing) : team_(std::max(1, team)), timing_(timing) {
  if (!(timing.probe_s > 0.0 && timing.settle_s >= 0.0 && timing.period_s > 0.0 && timing.min_probe_steps >= 1))
    throw std::invalid_argument("ThreadTuner: probe " + std::to_string(timing.probe_s) + " s, settle " + std::to_string(timing.settle_s) +
                                " s, period " + std::to_string(timing.period_s) + " s, " + std::to_string(timing.min_probe_steps) +
                                " steps: positive times and at least one step expected");
  current_ = team_;
  if (team_ > 1) start(Phase::probe_one);
}

void ThreadTuner::start(Phase phase) {
  phase_ = phase;
  if (phase == Phase::probe_one) current_ = 1;
  if (phase == Phase::probe_team) current_ = team_;
  elapsed_s_ = 0.0, counted_ = 0, counted_s_ = 0.0;
}

void ThreadTuner::step_took(double seconds, bool rebuilt_neighbours) {
  if (team_ == 1) return;
  elapsed_s_ += seconds;
  if (phase_ == Phase::run) {
    if (elapsed_s_ >= timing_.period_s) {
      start(Phase::probe_one);
      return;
    }
    if (current_ == 1 || rebuilt_neighbours) return;
    // The watch: the team's steps between probes, counted as a probe's.
    counted_s_ += seconds;
    if (++counted_ < timing_.min_probe_steps || counted_s_ < timing_.probe_s) return;
    const double watched_s = counted_s_ / counted_;
    counted_ = 0, counted_s_ = 0.0;
    if (watched_s > one_step_s_) {
      team_step_s_ = (2.0 * team_step_s_ + watched_s) / 3.0;
      current_ = 1;
      ++gave_up_team_;
    }
    return;
  }
  if (elapsed_s_ - seconds < timing_.settle_s || rebuilt_neighbours) return;
  counted_s_ += seconds;
  if (++counted_ < timing_.min_probe_steps || counted_s_ < timing_.probe_s) return;
  const double mean_s = counted_s_ / counted_;
  auto average_into = [&](double& kept) { kept = kept == 0.0 ? mean_s : (2.0 * kept + mean_s) / 3.0; };
  if (phase_ == Phase::probe_one) {
    average_into(one_step_s_);
    start(Phase::probe_team);
    return;
  }
  average_into(team_step_s_);
  const bool one_is_faster = one_step_s_ < team_step_s_;
  ++decisions_;
  chose_one_ += one_is_faster;
  current_ = one_is_faster ? 1 : team_;
  start(Phase::run);
}

}  // namespace ugm
