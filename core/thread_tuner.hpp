#pragma once
// How many OpenMP threads the next step uses: the team the run was given, or one alone, whichever
// the run measures faster. A step has three parallel loops, each ending at a barrier; when another
// process holds a core, the team member that shares it is descheduled for whole time slices and
// every barrier waits for it: 2 threads ran at 0.3-0.6x of one on this 2-core machine beside a busy
// process (issue 17), while passive waiting, the other cure, cost ~20 % on the idle machine.
// So every `period` of run time the tuner times one thread, then the team, and keeps the faster
// until the next probe.
//
// Measured, not assumed:
// - the first `settle` of a probe is not counted: a worker that ran goes on spinning for about
//   10 ms (libgomp's default spin) before it sleeps, and slows the one-thread probe beside a busy
//   process; a sleeping worker must wake for the team's;
// - nor is a step that rebuilt the neighbour list (several steps' work, now and then);
// - each mode's step time is averaged over its probes, the newest weighing one third: beside a
//   busy process one probe of the team can run clear of the stalls by chance, and must not decide
//   alone. A change of load is followed within a few periods;
// - and while the team runs, its steps are watched as a probe's are: a team that turns out slower
//   than one thread (a lucky probe, or a load that came after it) is given up at once, not at the
//   next probe. The team's worst case beside a busy process is then one probe's worth of slow
//   steps a period, where it was the whole period.
// The defaults cost about 1 % of a run (two probes of 50 ms in 2 s).
//
// Results do not depend on it: the engine sums in a fixed order whatever the thread count.
// A value type fed with step times, so its decisions are tested without a clock.

namespace ugm {

struct ThreadTunerTiming {
  double probe_s = 0.03;   // counted time of each probe (and at least min_probe_steps steps)
  double settle_s = 0.02;  // not counted at the start of each probe
  double period_s = 2.0;   // run time between decisions
  int min_probe_steps = 8;
};

class ThreadTuner {
 public:
  // team: the threads the run was given (1: nothing to choose).
  explicit ThreadTuner(int team, const ThreadTunerTiming& timing = {});

  int threads_for_next_step() const { return current_; }
  // The wall time of the step just taken with threads_for_next_step() threads.
  void step_took(double seconds, bool rebuilt_neighbours = false);

  int team() const { return team_; }
  // Probes decided so far, and how many of them chose one thread (for a bench or a log).
  int decisions() const { return decisions_; }
  int chose_one() const { return chose_one_; }
  // Times the watch gave the team up between probes.
  int gave_up_team() const { return gave_up_team_; }

 private:
  enum class Phase { probe_one, probe_team, run };
  void start(Phase phase);

  int team_;
  ThreadTunerTiming timing_;
  Phase phase_ = Phase::run;
  int current_ = 1;
  double elapsed_s_ = 0.0;  // in this phase
  int counted_ = 0;
  double counted_s_ = 0.0;
  double one_step_s_ = 0.0, team_step_s_ = 0.0;  // 0: not measured yet
  int decisions_ = 0, chose_one_ = 0, gave_up_team_ = 0;
};

}  // namespace ugm
