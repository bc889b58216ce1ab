#include "calib/curve_scatter.hpp"

#include <algorithm>
#include <cmath>

#include "calib/measured_band.hpp"

namespace ugm {

namespace {
constexpr int grid_points = 200;
}

std::optional<double> largest_deviation_from_mean(const std::vector<LoadingCurve>& curves, double pmax_N) {
  if (curves.size() < 2) return std::nullopt;
  double end = INFINITY;
  for (const LoadingCurve& c : curves) {
    if (c.compression_m.empty()) return std::nullopt;
    end = std::min(end, *std::max_element(c.compression_m.begin(), c.compression_m.end()));
  }
  std::optional<double> largest;
  std::vector<double> forces(curves.size());
  for (int k = 0; k <= grid_points; ++k) {
    const double u = end * k / grid_points;
    double mean = 0.0;
    bool all = true;
    for (std::size_t i = 0; i < curves.size() && all; ++i) {
      const auto f = value_at_first_reach(curves[i].compression_m, curves[i].force_N, u);
      if (!f) all = false;
      else forces[i] = *f, mean += *f / double(curves.size());
    }
    if (!all || mean < deviation_from_force_fraction * pmax_N) continue;
    for (double f : forces) largest = std::max(largest.value_or(0.0), std::abs(f - mean) / mean);
  }
  return largest;
}

LoadingCurve loading_curve_of(const Repetition& r) {
  if (!r.has_curve()) return {};
  const auto peak = std::max_element(r.force_N.begin(), r.force_N.end()) - r.force_N.begin() + 1;
  return {{r.compression_m.begin(), r.compression_m.begin() + peak}, {r.force_N.begin(), r.force_N.begin() + peak}};
}

std::optional<TripleDeviation> repetitions_deviation(const Experiment& e) {
  std::vector<LoadingCurve> curves;
  for (const Repetition& r : e.repetitions)
    if (r.has_curve()) curves.push_back(loading_curve_of(r));
  return deviation_over_triples(curves, e.pmax_kN * 1e3);
}

std::optional<TripleDeviation> deviation_over_triples(const std::vector<LoadingCurve>& curves, double pmax_N) {
  std::vector<double> values;
  const std::size_t n = curves.size();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      for (std::size_t c = b + 1; c < n; ++c)
        if (const auto d = largest_deviation_from_mean({curves[a], curves[b], curves[c]}, pmax_N)) values.push_back(*d);
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const std::size_t m = values.size();
  const double median = m % 2 ? values[m / 2] : 0.5 * (values[m / 2 - 1] + values[m / 2]);
  return TripleDeviation{median, values.front(), values.back(), static_cast<int>(m)};
}

}  // namespace ugm
