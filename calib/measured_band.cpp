#include "calib/measured_band.hpp"

#include <algorithm>
#include <cmath>

#include <gsl/gsl_statistics_double.h>

namespace ugm {

std::optional<double> value_at_first_reach(const std::vector<double>& x, const std::vector<double>& y, double at) {
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] < at) continue;
    if (k == 0 || x[k] == x[k - 1]) return y[k];
    const double t = (at - x[k - 1]) / (x[k] - x[k - 1]);
    return y[k - 1] + t * (y[k] - y[k - 1]);
  }
  return std::nullopt;
}

std::optional<double> force_at_compression(const Repetition& repetition, double compression_m) {
  return value_at_first_reach(repetition.compression_m, repetition.force_N, compression_m);
}

BgSpread bg_spread(const std::vector<double>& bg_percent) {
  BgSpread s;
  s.count = bg_percent.size();
  if (bg_percent.empty()) return s;
  s.mean_percent = gsl_stats_mean(bg_percent.data(), 1, bg_percent.size());
  s.min_percent = *std::min_element(bg_percent.begin(), bg_percent.end());
  s.max_percent = *std::max_element(bg_percent.begin(), bg_percent.end());
  s.stddev_percent = bg_percent.size() > 1 ? gsl_stats_sd_m(bg_percent.data(), 1, bg_percent.size(), s.mean_percent) : 0.0;
  return s;
}

MeasuredBand measured_band(const Experiment& experiment, double step_m) {
  MeasuredBand band;
  std::vector<double> bg;
  double reach_m = 0.0;
  for (const auto& r : experiment.repetitions) {
    if (r.bg_percent) bg.push_back(*r.bg_percent);
    if (r.has_curve()) reach_m = std::max(reach_m, *std::max_element(r.compression_m.begin(), r.compression_m.end()));
  }
  band.bg = bg_spread(bg);
  const auto n_points = static_cast<std::size_t>(std::floor(reach_m / step_m + 1e-9)) + 1;
  if (reach_m <= 0.0) return band;
  for (std::size_t g = 0; g < n_points; ++g) {
    const double u = static_cast<double>(g) * step_m;
    std::vector<double> forces;
    for (const auto& r : experiment.repetitions)
      if (r.has_curve())
        if (auto f = force_at_compression(r, u)) forces.push_back(*f);
    if (forces.empty()) continue;
    BandPoint p{u, 0, 0, 0, 0, forces.size()};
    p.mean_force_N = gsl_stats_mean(forces.data(), 1, forces.size());
    p.min_force_N = *std::min_element(forces.begin(), forces.end());
    p.max_force_N = *std::max_element(forces.begin(), forces.end());
    p.stddev_force_N = forces.size() > 1 ? gsl_stats_sd_m(forces.data(), 1, forces.size(), p.mean_force_N) : 0.0;
    band.points.push_back(p);
  }
  return band;
}

}  // namespace ugm
