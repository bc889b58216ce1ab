#pragma once
// How many OpenMP threads the next step uses: the team the run was given, or one alone, whichever
// the run measures faster. A step has three parallel loops, each ending at a barrier; when another
// process holds a core, the team member that shares it is descheduled for whole time slices and
// every barrier waits for it: 2 threads ran at 0.3-0.6x of one on this 2-core machine beside a busy
// process (issue 17), while passive waiting, the other cure, cost ~20 % on the idle machine.
// So every `period` steps the tuner times `probe` steps with one thread, then `probe` with the
// team, and keeps the faster until the next probe.
//
// Measured, not assumed: the first `settle` steps of a probe are not counted (a worker that was
// asleep must wake, one that ran must stop spinning, and both disturb the other mode's first
// steps), nor a step that rebuilt the neighbour list. Each mode's step time is averaged over its
// probes, the newest weighing one third: beside a busy process one probe of the team can run clear
// of the stalls by chance, and must not decide alone. A change of load decides within a few periods.
// A probe of 32 steps at 15 000 spheres lasts 35-70 ms here, several of the scheduler's slices.
//
// Results do not depend on it: the engine sums in a fixed order whatever the thread count.
// A value type fed with step times, so its decisions are tested without a clock.

namespace ugm {

class ThreadTuner {
 public:
  // team: the threads the run was given (1: nothing to choose).
  explicit ThreadTuner(int team, int probe_steps = 32, int period_steps = 1000, int settle_steps = 3);

  int threads_for_next_step() const { return current_; }
  // The wall time of the step just taken with threads_for_next_step() threads.
  void step_took(double seconds, bool rebuilt_neighbours = false);

  int team() const { return team_; }
  // Probes decided so far, and how many of them chose one thread (for a bench or a log).
  int decisions() const { return decisions_; }
  int chose_one() const { return chose_one_; }

 private:
  enum class Phase { probe_one, probe_team, run };
  void start(Phase phase);

  int team_, probe_steps_, period_steps_, settle_steps_;
  Phase phase_ = Phase::run;
  int current_ = 1;
  int steps_in_phase_ = 0, counted_ = 0;
  double sum_s_ = 0.0;
  double one_step_s_ = 0.0, team_step_s_ = 0.0;  // 0: not measured yet
  int decisions_ = 0, chose_one_ = 0;
};

}  // namespace ugm
