#include "calib/parameter_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "calib/calibration.hpp"
#include "calib/candidate_screening.hpp"

namespace ugm {

bool is_profiled_parameter(const std::string& name) { return name == "max_fractures" || name == "mu_wall"; }

std::vector<double> profile_grid(double base, double lower, double upper, bool whole_number) {
  if (!(lower <= base && base <= upper)) throw std::invalid_argument("profile grid: the base value lies outside its range");
  std::vector<double> values;
  if (whole_number) {
    for (long count = std::lround(base); count <= std::lround(upper); ++count) values.push_back(static_cast<double>(count));
    return values;
  }
  constexpr int intervals = 6;
  for (int k = 0; k <= intervals; ++k) values.push_back(lower + (upper - lower) * k / intervals);
  // The base value's runs are the fit's own: it costs nothing and anchors the profile at the base.
  if (std::none_of(values.begin(), values.end(), [&](double v) { return std::abs(v - base) <= 1e-12 * (upper - lower); })) values.push_back(base);
  std::sort(values.begin(), values.end());
  return values;
}

ProfileInterval profile_interval(const std::vector<double>& values, const std::vector<double>& chi2, bool whole_number, double threshold) {
  if (values.size() != chi2.size() || values.empty()) throw std::logic_error("profile interval: as many chi2 as values expected");
  ProfileInterval out;
  out.best = values.size();
  for (std::size_t k = 0; k < values.size(); ++k)
    if (std::isfinite(chi2[k]) && (out.best == values.size() || chi2[k] < chi2[out.best])) out.best = k;
  if (out.best == values.size()) throw std::runtime_error("profile: no value could be evaluated");
  const double limit = chi2[out.best] + threshold;
  auto inside = [&](std::size_t k) { return !std::isfinite(chi2[k]) || chi2[k] <= limit; };
  if (whole_number) {
    out.low = out.high = values[out.best];
    for (std::size_t k = 0; k < values.size(); ++k)
      if (inside(k)) out.low = std::min(out.low, values[k]), out.high = std::max(out.high, values[k]);
    return out;
  }
  // From the best outwards (step -1 or +1) to the first value outside; the end is the crossing
  // between it and the last value inside that has a chi2, linear in chi2, but never short of a
  // value not evaluated on the way (it stays inside); the grid's end where nothing lies outside.
  auto end_towards = [&](std::ptrdiff_t step) {
    std::size_t finite = out.best, last = out.best;
    for (std::ptrdiff_t k = static_cast<std::ptrdiff_t>(out.best) + step; k >= 0 && k < static_cast<std::ptrdiff_t>(values.size()); k += step) {
      const std::size_t at = static_cast<std::size_t>(k);
      if (!inside(at)) {
        const double t = (limit - chi2[finite]) / (chi2[at] - chi2[finite]);
        const double crossing = values[finite] + t * (values[at] - values[finite]);
        return step < 0 ? std::min(crossing, values[last]) : std::max(crossing, values[last]);
      }
      last = at;
      if (std::isfinite(chi2[at])) finite = at;
    }
    return step < 0 ? values.front() : values.back();
  };
  out.low = end_towards(-1);
  out.high = end_towards(+1);
  return out;
}

nlohmann::ordered_json ParameterProfile::to_json() const {
  nlohmann::ordered_json rows_json = nlohmann::ordered_json::array();
  for (const Row& r : rows) {
    nlohmann::ordered_json row = {{"value", r.value}, {"chi2", std::isfinite(r.chi2) ? nlohmann::ordered_json(r.chi2) : nlohmann::ordered_json(nullptr)}};
    if (!r.failed.empty()) row["failed"] = r.failed;
    rows_json.push_back(row);
  }
  return {{"parameter", parameter}, {"whole_number", whole_number}, {"best", best},  {"ci95", {low, high}},
          {"chi2_threshold", profile_chi2_95}, {"rows", rows_json}};
}

ParameterProfile profile_parameter(JointObjective& calibration, const ModelParameters& at_base, const std::string& parameter,
                                   const std::vector<double>& values, const std::vector<std::string>& fitted, const Eigen::MatrixXd& J,
                                   const std::function<void(const SeedRuns&)>& landed) {
  if (J.cols() != static_cast<Eigen::Index>(fitted.size()))
    throw std::logic_error("profile: " + std::to_string(J.cols()) + " base directions for " + std::to_string(fitted.size()) + " fitted parameters");
  ParameterProfile out;
  out.parameter = parameter;
  out.whole_number = is_whole_number_parameter(parameter);
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> least_squares(J);
  std::vector<Eigen::VectorXd> steps;
  std::vector<double> chi2;
  auto stepped = [&](const ModelParameters& p, const Eigen::VectorXd& delta) { return stepped_within_bounds(p, at_base, fitted, delta); };
  auto residuals_at = [&](const ModelParameters& p) {
    const Residuals& r = calibration.evaluate(p, landed).residuals;
    const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(r.values.data(), static_cast<Eigen::Index>(r.values.size()));
    if (v.size() != J.rows())
      throw std::logic_error("profile: " + std::to_string(v.size()) + " residuals for a Jacobian of " + std::to_string(J.rows()) + " rows");
    return v;
  };
  for (double value : values) {
    ModelParameters at_value = at_base;
    at_value.set(parameter, value);
    ParameterProfile::Row row{value, NAN, ""};
    try {
      // The base parameters' Gauss-Newton steps at this value, r + J delta = 0 in least squares,
      // each from the residuals where the last one led (a chord iteration: the screening's J
      // throughout). The chi2 is the last step's prediction.
      Eigen::VectorXd delta = Eigen::VectorXd::Zero(J.cols());
      Eigen::VectorXd residuals = residuals_at(at_value);
      for (int step = 1;; ++step) {
        const Eigen::VectorXd move = least_squares.solve(-residuals);
        delta += move;
        if (step == profile_steps) {
          row.chi2 = (residuals + J * move).squaredNorm();
          break;
        }
        residuals = residuals_at(stepped(at_value, delta));
      }
      steps.push_back(delta);
    } catch (const std::runtime_error& failed) {
      row.failed = failed.what();
      steps.push_back(Eigen::VectorXd());
    }
    chi2.push_back(row.chi2);
    out.rows.push_back(row);
  }
  ProfileInterval interval;
  try {
    interval = profile_interval(values, chi2, out.whole_number);
  } catch (const std::runtime_error&) {
    throw std::runtime_error("profile of " + parameter + ": no value could be evaluated (" + out.rows.front().failed + ")");
  }
  out.best = values[interval.best];
  out.low = interval.low, out.high = interval.high;
  out.start = at_base;
  out.start.set(parameter, out.best);
  out.start = stepped(out.start, steps[interval.best]);
  return out;
}

}  // namespace ugm
