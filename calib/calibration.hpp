#pragma once
// Inverse analysis: NLopt fits chosen model parameters to an experiment's measured curves and Bg
// through the objective of calib/objective.hpp, with common random numbers (one fixed set of K seed
// pairs for every parameter point), every run recorded in (and reused from) the run database, and
// the uncertainty of the answer from the residual Jacobian at the optimum.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/fit_file.hpp"
#include "calib/fit_uncertainty.hpp"
#include "calib/objective.hpp"
#include "calib/seed_runs.hpp"
#include "io/simulation.hpp"

namespace ugm {

// The search bounds the registry's parameter table declares (E 5-150 GPa, sigma_w 50-1000 MPa, Cw
// 0.02-1, ...); throws on a name nothing declares. Every parameter of the chosen model may be fitted.
Bounds default_bounds(const std::string& name);

// The central-difference step of a parameter at `value`: `relative` of the value, or of 5 % of its
// bounds' width near zero (well above the seed noise). The fit's Jacobian and the screening's base
// directions use it, so the screening at a fit reuses the fit's Jacobian runs.
double jacobian_step(double value, const Bounds& bounds, double relative);

// `p` with each of `names` set to its value in `from` moved by delta(i), clamped to its default
// bounds: a Gauss-Newton step (the diagnosis's starts, a profile's steps) that cannot leave a range.
ModelParameters stepped_within_bounds(ModelParameters p, const ModelParameters& from, const std::vector<std::string>& names,
                                      const Eigen::VectorXd& delta);

struct FitSpec {
  std::vector<std::string> fit;            // names of the fitted parameters
  ModelParameters start;                   // start point of the fitted ones, values of the others
  std::map<std::string, Bounds> bounds;    // missing: default_bounds
  int seeds = 8;                           // K seed pairs (packing k, strength k), k = 1..K
  // gauss-newton: least squares on the residual vector (calib/least_squares_search.hpp), its max_evals
  // counting every point, Jacobian points included, and the uncertainty from central differences at
  // its answer whose one side is its last forward points (n points more); the others: NLopt on the
  // sum of squares (calib/box_search.hpp), then central differences at the optimum (2n points).
  std::string algorithm = "bobyqa";        // gauss-newton, bobyqa, sbplx, cobyla, neldermead
  bool global = false;                     // a DIRECT-L stage (half the evaluations) before the local search
  std::string global_algorithm = "direct-l";
  int max_evals = 40;
  double xtol_rel = 1e-3;                  // in the normalised [0, 1] coordinates of the bounds
  double jacobian_step_relative = 0.10;    // the difference steps (the command line: 0.20 after gauss-newton, apps/command_fit.cpp)
  ObjectiveSpec objective;
  RunOptions run;                          // cache, speed, time-step safety; seeds are set per run
  int parallel_seeds = 0;                  // 0: as many as cores (each run on cores / parallel threads)
  // An instrument parameter may be fitted: each point reads the record its own way (no run more; the
  // instrument never enters a simulation). Only a diagnosis's extended fit sets it: `fit` takes the
  // record as the instrument given reads it.
  bool search_instrument = false;

  // Throws std::invalid_argument on an unknown name or algorithm, a start outside its bounds,
  // K < 1, max_evals < 0: before any simulation. max_evals 0: no search, the start point's
  // uncertainty only (the last step of the staged procedure).
  void validate() const;
};

// The points a search is given when none is asked for: for gauss-newton 5 (n + 1), the start and
// its Jacobian and up to four iterations, which it stops as soon as a step moves every parameter by
// less than one standard error (the main job: one, 8 points, and the uncertainty's 3 mirror points:
// 88 runs of K = 8 for E, sigma_w and Cw); 40 for the derivative-free searches.
int default_max_evals(const std::string& algorithm, std::size_t fitted);

struct FitProgress {
  int evaluation = 0, max_evaluations = 0;
  double objective = 0.0, best_objective = 0.0;
  ModelParameters best;
  double elapsed_s = 0.0;
  std::string stage;
};

// One experiment's part of a fit: its targets (scales pooled with its own seed scatter) and its K
// seeds at the optimum.
struct ExperimentFit {
  std::string experiment;
  MeasuredTargets targets;
  std::vector<RunResult> best_runs;
};

struct FitResult {
  nlohmann::ordered_json json;  // the result file (README, "fit result file")
  ModelParameters best;
  std::vector<ExperimentFit> experiments;  // in the order given
  std::vector<RunResult> best_runs;  // the first experiment's K seeds at the optimum
  MeasuredTargets targets;           // the first experiment's
  int evaluations = 0, runs_simulated = 0, runs_reused = 0;
};

FitResult run_fit(const RunPlace& database, const Experiment& experiment, const FitSpec& spec,
                  const std::function<void(const FitProgress&)>& progress = {});
// A joint fit: one objective, the residuals of every experiment one after the other (each scaled by
// its own repetitions and seed scatter), the same K seed pairs in each; what one load level cannot
// pin (Cw) two may. The study and the result are named after the ids joined by "_and_".
FitResult run_fit(const RunPlace& database, const std::vector<Experiment>& experiments, const FitSpec& spec,
                  const std::function<void(const FitProgress&)>& progress = {});
// At least one experiment, none given twice (each enters the objective once); throws otherwise.
void check_fit_experiments(const std::vector<Experiment>& experiments);
// The experiments' ids joined by "_and_": a joint fit's study and result name.
std::string fit_name_of(const std::vector<Experiment>& experiments);

// The K seed pairs (k, k), k = 1..K, of one parameter point (calib/seed_runs.hpp): the fit's
// common random numbers, with the fit's run options and parallel seeds.
SeedRuns simulate_seeds(const RunPlace& database, const Experiment& experiment, const ModelParameters& parameters,
                        const FitSpec& spec);

}  // namespace ugm
