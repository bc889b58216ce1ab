#pragma once
// What the simulation gets wrong at a fit, observable by observable (issue 16 item 1): for one
// experiment, the compression at each force level of the objective, Bg and each sieve class's
// change of retained share, each set against its noise (the seed scatter of the mean of K, the
// repetitions' scatter of the mean of n, and the fit's parameter uncertainty through forward
// differences) as a z; then the curve, Bg and the sieves each as one test (GroupTest), and one
// line saying which miss beyond the noise. Pure: the runs come from the caller.

#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "calib/objective.hpp"
#include "calib/validation.hpp"
#include "io/experiment.hpp"
#include "io/simulation.hpp"

namespace ugm {

struct ObservableMisfit {
  std::string name;  // "u at 12.9 kN", "Bg", "sieve 8 mm"
  std::string unit;  // mm, %, points
  MisfitTest test;
  double p_value = 1.0;  // two-sided, normal: a reading aid; the verdict is the groups'
  // A sieve class nothing moved in or out of (zero in every run and repetition) says nothing.
  bool says_nothing() const { return unit == "points" && test.simulated == 0.0 && test.measured == 0.0 && test.seed_sd_of_mean == 0.0; }
};

// The observables are judged in groups, since the levels of one curve move together (a soft
// specimen is soft at every level): ten correlated z of 1.5 are one miss, not ten near-misses.
//   the curve: chi2 = r^T (I + A C A^T)^-1 r over the L levels, r the level residuals whitened by
//     the objective's pooled covariance (calib/objective.hpp), A their sensitivity to the
//     propagated parameters, C those parameters' covariance; L degrees of freedom;
//   Bg: z^2, 1 degree of freedom;
//   the sieves: the sum of z^2 over the classes where anything moved but the coarsest of them (the
//     changes sum to zero, so it repeats the rest), one degree each; only from three classes that
//     moved on (two are Bg again).
// Holm's adjustment across the groups; a group misses beyond the noise when its adjusted p < 0.05.
struct GroupTest {
  std::string name;  // "the curve", "Bg", "the sieves"
  double statistic = 0.0;
  int dof = 0;
  double p_value = 1.0, p_holm = 1.0;
  bool beyond_noise() const { return p_holm < 0.05; }
};

struct MisfitSignature {
  std::string experiment;
  std::vector<ObservableMisfit> observables;
  std::vector<GroupTest> groups;
  std::vector<std::string> beyond_noise() const;  // the groups' names, in order
  std::string verdict() const;                    // one line
  nlohmann::ordered_json to_json() const;
};

// The runs of one parameter moved by `step` (common random numbers: the same seeds as the base).
// With `behind` given, `runs` and `behind` are the two points of a central difference `step` apart
// (the diagnosis's, whose screening simulates them anyway); without, `runs` is the base moved by
// `step` (validation's +1 se point).
struct ParameterShift {
  std::string name;
  double step = 0.0;
  std::vector<RunResult> runs;
  std::vector<RunResult> behind;
};

// base: K runs at the fit; shifts: one per propagated parameter, in the order of `covariance`'s rows
// (empty with no shifts: the parameters' uncertainty is left out). The levels are the objective's
// (spec.level_fractions); the sieves enter where the repetitions have sieve masses. Throws when the
// experiment has no measured curves or a repetition never reaches a level.
// noise_from, when given, sets the seed scatter (each observable's sd and the curve's pooled
// covariance) in place of `base`'s own: two models, or subsets of one model's seeds, are then
// measured with one yardstick (the held-out comparison and its jackknife).
MisfitSignature misfit_signature(const Experiment& experiment, const ObjectiveSpec& spec, const std::vector<RunResult>& base,
                                 const std::vector<ParameterShift>& shifts, const Eigen::MatrixXd& covariance,
                                 const std::vector<RunResult>* noise_from = nullptr);

}  // namespace ugm
