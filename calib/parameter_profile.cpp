#include "calib/count_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "calib/calibration.hpp"

namespace ugm {

nlohmann::ordered_json CountProfile::to_json() const {
  nlohmann::ordered_json rows_json = nlohmann::ordered_json::array();
  for (const Row& r : rows) {
    nlohmann::ordered_json row = {{"count", r.count}, {"chi2", std::isfinite(r.chi2) ? nlohmann::ordered_json(r.chi2) : nlohmann::ordered_json(nullptr)}};
    if (!r.failed.empty()) row["failed"] = r.failed;
    rows_json.push_back(row);
  }
  return {{"parameter", parameter}, {"best", best}, {"ci95", {low, high}}, {"chi2_threshold", profile_chi2_95}, {"rows", rows_json}};
}

CountProfile profile_count(JointObjective& calibration, const ModelParameters& at_base, const std::string& parameter, int highest,
                           const std::vector<std::string>& fitted, const Eigen::MatrixXd& J,
                           const std::function<void(const SeedRuns&)>& landed) {
  if (J.cols() != static_cast<Eigen::Index>(fitted.size()))
    throw std::logic_error("count profile: " + std::to_string(J.cols()) + " base directions for " + std::to_string(fitted.size()) + " fitted parameters");
  CountProfile out;
  out.parameter = parameter;
  const int base = static_cast<int>(std::lround(at_base.value(parameter)));
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> least_squares(J);
  std::vector<Eigen::VectorXd> steps;
  for (int count = base; count <= highest; ++count) {
    ModelParameters p = at_base;
    p.set(parameter, count);
    CountProfile::Row row{count, NAN, ""};
    try {
      const Residuals& r = calibration.evaluate(p, landed).residuals;
      const Eigen::VectorXd values = Eigen::Map<const Eigen::VectorXd>(r.values.data(), static_cast<Eigen::Index>(r.values.size()));
      if (values.size() != J.rows())
        throw std::logic_error("count profile: " + std::to_string(values.size()) + " residuals for a Jacobian of " + std::to_string(J.rows()) + " rows");
      // The base parameters' Gauss-Newton step at this count: r + J delta = 0 in least squares.
      const Eigen::VectorXd delta = least_squares.solve(-values);
      row.chi2 = (values + J * delta).squaredNorm();
      steps.push_back(delta);
    } catch (const std::runtime_error& failed) {
      row.failed = failed.what();
      steps.push_back(Eigen::VectorXd());
    }
    out.rows.push_back(row);
  }
  std::size_t best = out.rows.size();
  for (std::size_t k = 0; k < out.rows.size(); ++k)
    if (std::isfinite(out.rows[k].chi2) && (best == out.rows.size() || out.rows[k].chi2 < out.rows[best].chi2)) best = k;
  if (best == out.rows.size()) throw std::runtime_error("count profile of " + parameter + ": no count could be evaluated (" + out.rows.front().failed + ")");
  out.best = out.rows[best].count;
  out.low = out.high = out.best;
  // The interval: every count within the threshold, and a count that could not be evaluated counts
  // as inside (it cannot be ruled out).
  for (const CountProfile::Row& r : out.rows)
    if (!std::isfinite(r.chi2) || r.chi2 - out.rows[best].chi2 <= profile_chi2_95) out.low = std::min(out.low, r.count), out.high = std::max(out.high, r.count);
  out.start = at_base;
  out.start.set(parameter, out.best);
  for (std::size_t i = 0; i < fitted.size(); ++i) {
    const Bounds b = default_bounds(fitted[i]);
    out.start.set(fitted[i], std::clamp(at_base.value(fitted[i]) + steps[best](static_cast<Eigen::Index>(i)), b.lower, b.upper));
  }
  return out;
}

}  // namespace ugm
