#pragma once
// A fit's uncertainty from the Jacobian J of its scaled residuals at the optimum: the linearised
// covariance, each parameter's standard error and 95 % interval, whether the data see it at all,
// the floor that the measured repetitions set, and warnings naming what the data cannot tell
// apart. The fit and the refits of the diagnosis share it.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace ugm {

struct Bounds {
  double lower, upper;
};

struct FittedParameter {
  std::string name;
  double value;
  Bounds bounds;
  double jacobian_step;  // half the central-difference step J was taken with
};

struct ParameterInterval {
  bool identifiable = false;  // a direction the data see, and a 95 % interval narrower than the bounds
  double stderr_ = 0.0, ci95_lower = 0.0, ci95_upper = 0.0;  // the interval clipped to the bounds
  double stderr_unlimited_seeds = 0.0;
};

struct LinearisedUncertainty {
  std::vector<ParameterInterval> parameters;  // in the order of J's columns
  Eigen::MatrixXd covariance;
  nlohmann::ordered_json correlation;            // rows; null where either side is not identifiable
  std::vector<std::string> warnings;
};

// The linearised covariance (J^T J)^-1 times `scale`, on the directions the data see; a
// parameter with a share of more than 0.1 in a direction they do not see is flagged in `flat`.
Eigen::MatrixXd linearised_covariance(const Eigen::MatrixXd& J, double scale, std::vector<bool>& flat);

// scale: max(1, chi2 / dof), so that a misfit larger than the scatter widens the intervals;
// t_quantile: Student t at 0.975 on the residual scales' degrees of freedom. repetitions: per
// residual, the n measured repetitions behind it (Residuals::repetitions). Each residual's scale is
// sd sqrt(1/n + 1/K); with exact simulated means (K unlimited) it would be sd sqrt(1/n), so each row
// of J grows by sqrt(1 + n/K): stderr_unlimited_seeds, the floor that more seeds cannot pass.
LinearisedUncertainty linearised_uncertainty(const Eigen::MatrixXd& J, const std::vector<std::size_t>& repetitions, int seeds, double scale,
                                             double t_quantile, const std::vector<FittedParameter>& fitted);

}  // namespace ugm
