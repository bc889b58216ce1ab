#pragma once
// The objective of a fit over one or more experiments: at a parameter point, K seed pairs (k, k) of
// each experiment (common random numbers, reused from the run database when recorded), and every
// experiment's scaled residuals one after the other (calib/objective.hpp). Memoised by parameter
// point, so a search, its Jacobian and a diagnosis's screening that meet the same point pay once.

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "calib/objective.hpp"
#include "calib/seed_runs.hpp"
#include "io/experiment.hpp"
#include "io/simulation.hpp"

namespace ugm {

using MemoKey = std::pair<std::vector<std::string>, std::vector<double>>;

class JointObjective {
 public:
  struct Point {
    Residuals residuals;          // every experiment's, one after the other
    std::vector<SeedRuns> runs;   // per experiment, in the order given
  };

  // Each record is read as `reading`'s instrument reads it; a point whose instrument differs (an
  // instrument parameter searched by a diagnosis's extended fit) reads it its own way, no run more:
  // the instrument never enters a simulation. With several experiments each residual is named
  // "ID: ..."; with one, plainly.
  JointObjective(RunPlace database, const std::vector<Experiment>& experiments, const ObjectiveSpec& objective,
                 const ModelParameters& reading, int seeds, RunOptions run, int parallel_seeds);

  // pool_seed_scatter: this point's seeds give each experiment the seed scatter pooled into its
  // residual scales from now on (the fit does it once, at its start point, before anything else).
  // `landed` hears of each experiment's runs when they were not yet memoised (to link them to a study).
  const Point& evaluate(const ModelParameters& p, const std::function<void(const SeedRuns&)>& landed = {}, bool pool_seed_scatter = false);

  // The residuals at `a` minus those at `b` over, per experiment, the seed pairs whose runs are done
  // at both points, each pair asked for alone: when one pair's run fails (the rate check), a
  // derivative is taken from the others, their common random numbers kept, instead of being lost.
  // `dropped` names each pair left out and why. Throws when an experiment keeps fewer than two.
  struct PairedDifference {
    std::vector<double> values;
    std::vector<std::string> dropped;
  };
  PairedDifference difference_over_completed_pairs(const ModelParameters& a, const ModelParameters& b,
                                                   const std::function<void(const SeedRuns&)>& landed = {});

  // The same objective over the record read by another instrument (an instrument candidate of the
  // diagnosis): new targets, an empty memo; every run it asks for is the same simulation as before.
  JointObjective read_as(const ModelParameters& reading) const {
    return JointObjective(database_, experiments_, objective_, reading, seeds_, run_, parallel_seeds_);
  }

  const std::vector<Experiment>& experiments() const { return experiments_; }
  const std::vector<MeasuredTargets>& targets() const { return targets_; }
  // The targets as `p`'s instrument reads the record (pooled as targets() are).
  const std::vector<MeasuredTargets>& targets_at(const ModelParameters& p);
  const ObjectiveSpec& objective() const { return objective_; }
  int seeds() const { return seeds_; }

 private:
  RunPlace database_;
  std::vector<Experiment> experiments_;
  ObjectiveSpec objective_;
  std::vector<MeasuredTargets> targets_;
  // Other readings' targets, by instrument, and the runs the scales were pooled with (to pool those
  // the same way: a reading shifts the measured means, not the seed scatter).
  std::map<MemoKey, std::vector<MeasuredTargets>> reread_targets_;
  std::vector<std::vector<RunResult>> pooled_with_;
  int seeds_;
  RunOptions run_;
  int parallel_seeds_;
  ModelParameters reading_;
  std::map<MemoKey, Point> memo_;
};

// A point's identity for the memo: its variant of every role, every declared parameter's value and
// whether contacts may fail. (The values alone confused variants whose own parameters had equal
// values: size-exponent alpha 0.5 and size-dependent beta 0.5.)
MemoKey memo_key(const ModelParameters& p);
// A reading's identity: the instrument variant and its parameters' values.
MemoKey instrument_key(const ModelParameters& p);

}  // namespace ugm
