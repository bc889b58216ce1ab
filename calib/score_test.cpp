#include "calib/score_test.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace ugm {

ScoreTest score_test(const Eigen::VectorXd& r, const Eigen::MatrixXd& J, const Eigen::VectorXd& s) {
  if (s.size() != r.size() || (J.cols() > 0 && J.rows() != r.size()))
    throw std::invalid_argument("score test: " + std::to_string(r.size()) + " residuals, a sensitivity of " + std::to_string(s.size()) +
                                " and a Jacobian of " + std::to_string(J.rows()) + " rows; expected the same count");
  ScoreTest t;
  Eigen::VectorXd s_perp = s;
  if (J.cols() > 0) {
    // Least squares by a rank-revealing QR: a base Jacobian with a flat direction (a parameter the
    // data do not see) still projects onto what it spans.
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(J);
    s_perp = s - J * qr.solve(s);
  }
  const double all = s.squaredNorm();
  t.information = s_perp.squaredNorm();
  t.absorbed_share = all > 0.0 ? std::clamp(1.0 - t.information / all, 0.0, 1.0) : 1.0;
  // Below 1e-12 of the sensitivity is left: round-off of the projection, not a direction.
  if (!(t.information > 1e-12 * all) || all == 0.0) {
    t.information = 0.0;
    return t;
  }
  const double score = s_perp.dot(r);
  t.statistic = score * score / t.information;
  t.p_value = gsl_cdf_chisq_Q(t.statistic, 1.0);
  t.step = -score / t.information;
  t.step_stderr = 1.0 / std::sqrt(t.information);
  return t;
}

std::vector<double> holm_adjusted(const std::vector<double>& p) {
  const std::size_t n = p.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> adjusted(n);
  double running = 0.0;
  for (std::size_t rank = 0; rank < n; ++rank) {
    const std::size_t i = order[rank];
    running = std::max(running, std::min(1.0, double(n - rank) * p[i]));
    adjusted[i] = running;
  }
  return adjusted;
}

}  // namespace ugm
