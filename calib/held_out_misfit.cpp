#include "calib/held_out_misfit.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace ugm {

nlohmann::ordered_json PredictionMisfit::to_json() const {
  return {{"chi2", chi2}, {"dof", dof}, {"curve_rms_percent", curve_rms_percent}, {"bg_error_points", bg_error_points},
          {"sieves_rms_points", sieves_rms_points}};
}

PredictionMisfit prediction_misfit(const MisfitSignature& s) {
  PredictionMisfit m;
  for (const GroupTest& g : s.groups) m.chi2 += g.statistic, m.dof += g.dof;
  double curve = 0.0, sieves = 0.0;
  int levels = 0, classes = 0;
  for (const ObservableMisfit& o : s.observables) {
    const double error = o.test.simulated - o.test.measured;
    if (o.unit == "mm" && o.test.measured != 0.0) curve += std::pow(100.0 * error / o.test.measured, 2), ++levels;
    if (o.name == "Bg") m.bg_error_points = error;
    if (o.unit == "points") sieves += error * error, ++classes;
  }
  if (levels > 0) m.curve_rms_percent = std::sqrt(curve / levels);
  if (classes > 0) m.sieves_rms_points = std::sqrt(sieves / classes);
  return m;
}

nlohmann::ordered_json HeldOutComparison::to_json() const {
  return {{"experiment", experiment}, {"fitted_on", fitted_on}, {"before", before.to_json()}, {"after", after.to_json()},
          {"chi2_gain", chi2_gain}, {"chi2_gain_ci95", {gain_low, gain_high}}};
}

HeldOutComparison compare_held_out(const Experiment& read_before, const Experiment& read_after, const ObjectiveSpec& objective,
                                   const std::vector<RunResult>& before, const std::vector<RunResult>& after,
                                   const std::vector<std::string>& fitted_on) {
  if (before.size() != after.size() || before.empty())
    throw std::invalid_argument(read_before.id + ": the two models' runs are not on the same seeds (" + std::to_string(before.size()) + " and " +
                                std::to_string(after.size()) + ")");
  const Eigen::MatrixXd none(0, 0);
  // One yardstick for both models, the same for every subset: each model's seed scatter over all K
  // in turn, and the two readings averaged, so a model is not favoured for scattering more.
  auto misfit_of = [&](const Experiment& e, const std::vector<RunResult>& runs, const std::vector<RunResult>& yardstick) {
    return prediction_misfit(misfit_signature(e, objective, runs, {}, none, &yardstick));
  };
  auto averaged = [](PredictionMisfit a, const PredictionMisfit& b) {
    a.chi2 = 0.5 * (a.chi2 + b.chi2);
    return a;
  };
  auto both = [&](const std::vector<RunResult>& b, const std::vector<RunResult>& a) {
    return std::pair{averaged(misfit_of(read_before, b, before), misfit_of(read_before, b, after)),
                     averaged(misfit_of(read_after, a, before), misfit_of(read_after, a, after))};
  };
  HeldOutComparison out;
  out.experiment = read_before.id;
  out.fitted_on = fitted_on;
  std::tie(out.before, out.after) = both(before, after);
  out.chi2_gain = out.before.chi2 - out.after.chi2;
  out.gain_low = out.gain_high = out.chi2_gain;
  const std::size_t K = before.size();
  if (K < 2) return out;  // (a diagnosis refuses K = 1)
  // The jackknife over the seeds: each seed pair left out of both sides at once. The yardstick
  // stays the one of all K, so K = 2 leaves one seed a side, and Student's t on one degree of
  // freedom (12.7) makes that interval wide: honest, where taking the gain alone for both ends had
  // let any positive gain count as beyond the seed noise.
  std::vector<double> gains;
  for (std::size_t k = 0; k < K; ++k) {
    std::vector<RunResult> b, a;
    for (std::size_t i = 0; i < K; ++i)
      if (i != k) b.push_back(before[i]), a.push_back(after[i]);
    const auto [left_before, left_after] = both(b, a);
    gains.push_back(left_before.chi2 - left_after.chi2);
  }
  double mean = 0.0;
  for (double g : gains) mean += g / double(K);
  double ss = 0.0;
  for (double g : gains) ss += (g - mean) * (g - mean);
  const double se = std::sqrt(double(K - 1) / double(K) * ss);
  const double t = gsl_cdf_tdist_Pinv(0.975, double(K - 1));
  out.gain_low = out.chi2_gain - t * se;
  out.gain_high = out.chi2_gain + t * se;
  return out;
}

}  // namespace ugm
