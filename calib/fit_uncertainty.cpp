#include "calib/fit_uncertainty.hpp"

#include <algorithm>
#include <cmath>

#include "core/number_text.hpp"

namespace ugm {

Eigen::MatrixXd linearised_covariance(const Eigen::MatrixXd& J, double scale, std::vector<bool>& flat) {
  const Eigen::Index n = J.cols();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(J.transpose() * J);
  const double largest = std::max(eig.eigenvalues().maxCoeff(), 1e-300);
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index k = 0; k < eig.eigenvalues().size(); ++k) {
    const double lambda = eig.eigenvalues()(k);
    const Eigen::VectorXd v = eig.eigenvectors().col(k);
    if (lambda > 1e-10 * largest && lambda > 1e-12) {
      cov += v * v.transpose() / lambda;
    } else {
      for (Eigen::Index i = 0; i < n; ++i)
        if (std::abs(v(i)) > 0.1) flat[static_cast<std::size_t>(i)] = true;
    }
  }
  return cov * scale;
}

LinearisedUncertainty linearised_uncertainty(const Eigen::MatrixXd& J, const std::vector<std::size_t>& repetitions, int seeds, double scale,
                                             double t_quantile, const std::vector<FittedParameter>& fitted) {
  const std::size_t n = fitted.size();
  LinearisedUncertainty out;
  std::vector<bool> flat(n, false);
  out.covariance = linearised_covariance(J, scale, flat);
  Eigen::MatrixXd J_unlimited_seeds = J;
  for (Eigen::Index k = 0; k < J.rows(); ++k)
    J_unlimited_seeds.row(k) *= std::sqrt(1.0 + double(repetitions.at(static_cast<std::size_t>(k))) / double(seeds));
  std::vector<bool> flat_unlimited(n, false);
  const Eigen::MatrixXd cov_unlimited_seeds = linearised_covariance(J_unlimited_seeds, scale, flat_unlimited);

  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    const FittedParameter& f = fitted[i];
    ParameterInterval u;
    const double se = std::sqrt(std::max(0.0, out.covariance(ii, ii)));
    const bool sees = J.col(ii).norm() > 0.0;
    u.identifiable = !flat[i] && sees && 2 * t_quantile * se < f.bounds.upper - f.bounds.lower;
    if (u.identifiable) {
      u.stderr_ = se;
      u.ci95_lower = std::max(f.bounds.lower, f.value - t_quantile * se);
      u.ci95_upper = std::min(f.bounds.upper, f.value + t_quantile * se);
      u.stderr_unlimited_seeds = std::sqrt(std::max(0.0, cov_unlimited_seeds(ii, ii)));
    } else {
      out.warnings.push_back(f.name + " is not identifiable from these data: changing it by +-" + number_text(f.jacobian_step) +
                             (sees ? " is not told apart from the others within the bounds" : " changes no residual at all") +
                             "; its value is the optimiser's last point, not a measurement");
    }
    out.parameters.push_back(u);
  }
  out.correlation = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < n; ++i) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (std::size_t j = 0; j < n; ++j) {
      const ParameterInterval &a = out.parameters[i], &b = out.parameters[j];
      if (!a.identifiable || !b.identifiable || a.stderr_ == 0 || b.stderr_ == 0) {
        row.push_back(nullptr);
        continue;
      }
      const double c = out.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) / (a.stderr_ * b.stderr_);
      row.push_back(c);
      if (j < i && std::abs(c) > 0.9)
        out.warnings.push_back(fitted[i].name + " and " + fitted[j].name + " trade off (correlation " + number_text(std::round(c * 100) / 100) +
                               "): the data pin down a combination of them better than either");
    }
    out.correlation.push_back(row);
  }
  return out;
}

}  // namespace ugm
