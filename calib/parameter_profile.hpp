#pragma once
// A whole-number candidate of the diagnosis (max_fractures, a count) estimated by its profile
// instead of one Gauss-Newton step: at each count from the base value up, the calibration set's
// runs with the count there (K seed pairs each, common random numbers) and the base parameters
// moved by their Gauss-Newton step from the screening's Jacobian, so each count's chi2 is the best
// the base parameters can do with it (to first order). The estimate is the count of the smallest
// chi2 and its 95 % interval the counts within chi2(1, 0.95) = 3.84 of it (a profile likelihood
// ratio). Why: a count's effect saturates (few particles fracture a third time), so one linear step
// from the base undershoots it: on the 8 x 8 mini design the step said 1.85 +- 0.47 for a planted 5
// (results/diagnosis-power-study.md).

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "calib/joint_objective.hpp"
#include "core/model_parameters.hpp"

namespace ugm {

inline constexpr double profile_chi2_95 = 3.841458820694124;  // chi2 with 1 degree of freedom, its 95 % quantile

struct CountProfile {
  struct Row {
    int count = 0;
    double chi2 = 0.0;     // after the base parameters' Gauss-Newton step; NAN where a run failed
    std::string failed;    // why the count could not be evaluated (a run failed the rate check)
  };
  std::string parameter;
  std::vector<Row> rows;   // from the base value up
  int best = 0, low = 0, high = 0;
  ModelParameters start;   // the best count with the base parameters at their step there: the refit's start
  nlohmann::ordered_json to_json() const;
};

// calibration: the objective over the calibration set alone, its scales pooled at the base fit;
// at_base: the fit's model with the count's variant chosen (the base model bit for bit);
// J: the calibration set's rows of the screening's base directions (d residuals / d fitted).
// Throws when no count could be evaluated, or when J's rows do not match the objective's.
CountProfile profile_count(JointObjective& calibration, const ModelParameters& at_base, const std::string& parameter, int highest,
                           const std::vector<std::string>& fitted, const Eigen::MatrixXd& J,
                           const std::function<void(const SeedRuns&)>& landed = {});

}  // namespace ugm
