#pragma once
// The screening statistic of the discrepancy analysis (issue 16): Rao's score (Lagrange-multiplier)
// test of one candidate extension of the model at the base fit, without fitting it. The residuals r
// are scaled so that under the base model they are independent with unit variance; J holds their
// sensitivity to the fitted base parameters and s their sensitivity to the candidate's parameter at
// its base value. A refit of the base parameters would soak up every part of s that lies in the
// span of J, so only the rest, s_perp = (I - J (J^T J)^-1 J^T) s, can show the candidate:
//   LM = (s_perp^T r)^2 / (s_perp^T s_perp),  chi-square with 1 degree of freedom under the base.
// With r at the base fit, J^T r = 0 and s_perp^T r = s^T r, so LM is the squared slope of the
// objective along the candidate over its information.

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace ugm {

struct ScoreTest {
  double statistic = 0.0;       // LM; 0 when the base parameters absorb the candidate
  double p_value = 1.0;         // P(chi2_1 > LM)
  double information = 0.0;     // s_perp^T s_perp: how much of the candidate the base cannot absorb
  double absorbed_share = 0.0;  // 1 - |s_perp|^2 / |s|^2 (1: indistinguishable from a base refit)
  // The change of the candidate's parameter that one Gauss-Newton step from the base would make,
  // delta = -s_perp^T r / s_perp^T s_perp (r is simulated minus measured, s its derivative), with
  // its standard error 1 / sqrt(information).
  double step = 0.0, step_stderr = 0.0;
};

// r: m scaled residuals; J: m x p (p may be 0); s: m. Throws on mismatched sizes.
ScoreTest score_test(const Eigen::VectorXd& r, const Eigen::MatrixXd& J, const Eigen::VectorXd& s);

// Holm's step-down adjustment: p-values that control the family-wise error rate across the
// candidates, in the order given (each at least its raw value, at most 1, monotone in rank).
std::vector<double> holm_adjusted(const std::vector<double>& p_values);

}  // namespace ugm
