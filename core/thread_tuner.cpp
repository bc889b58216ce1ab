#include "core/thread_tuner.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ugm {

ThreadTuner::ThreadTuner(int team, int probe_steps, int period_steps, int settle_steps)
    : team_(std::max(1, team)), probe_steps_(probe_steps), period_steps_(period_steps), settle_steps_(settle_steps) {
  if (probe_steps < 1 || settle_steps < 0 || period_steps < 2 * (probe_steps + settle_steps))
    throw std::invalid_argument("ThreadTuner: probes of " + std::to_string(settle_steps) + " + " + std::to_string(probe_steps) +
                                " steps in a period of " + std::to_string(period_steps) + ": the period must hold both probes");
  current_ = team_;
  if (team_ > 1) start(Phase::probe_one);
}

void ThreadTuner::start(Phase phase) {
  phase_ = phase;
  current_ = phase == Phase::probe_one ? 1 : phase == Phase::probe_team ? team_ : current_;
  steps_in_phase_ = 0, counted_ = 0, sum_s_ = 0.0;
}

void ThreadTuner::step_took(double seconds, bool rebuilt_neighbours) {
  if (team_ == 1) return;
  ++steps_in_phase_;
  if (phase_ == Phase::run) {
    if (steps_in_phase_ >= period_steps_ - 2 * (probe_steps_ + settle_steps_)) start(Phase::probe_one);
    return;
  }
  if (steps_in_phase_ <= settle_steps_ || rebuilt_neighbours) return;
  sum_s_ += seconds;
  if (++counted_ < probe_steps_) return;
  const double mean_s = sum_s_ / probe_steps_;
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
