#include "core/volume_gradation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ugm {

namespace {
template <class... Ts>
struct overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
overloaded(Ts...) -> overloaded<Ts...>;

std::string at(std::size_t i) { return "entry " + std::to_string(i); }
}  // namespace

VolumeGradation VolumeGradation::sieve_table(std::vector<double> sieves_m,
                                             std::vector<double> passing_fraction) {
  const std::string what = "gradation sieve table: ";
  if (sieves_m.size() != passing_fraction.size())
    throw std::invalid_argument(what + std::to_string(sieves_m.size()) + " sieves but " +
                                std::to_string(passing_fraction.size()) + " passing values");
  if (sieves_m.size() < 2) throw std::invalid_argument(what + "at least two sieves are needed");
  for (std::size_t i = 0; i < sieves_m.size(); ++i) {
    if (!(sieves_m[i] > 0.0))
      throw std::invalid_argument(what + at(i) + ": sieve must be positive, got " + std::to_string(sieves_m[i]));
    if (i > 0 && !(sieves_m[i] > sieves_m[i - 1]))
      throw std::invalid_argument(what + at(i) + ": sieves must increase, got " + std::to_string(sieves_m[i]) +
                                  " after " + std::to_string(sieves_m[i - 1]));
    if (!(passing_fraction[i] >= 0.0 && passing_fraction[i] <= 1.0))
      throw std::invalid_argument(what + at(i) + ": passing fraction must lie in [0, 1], got " +
                                  std::to_string(passing_fraction[i]));
    if (i > 0 && passing_fraction[i] < passing_fraction[i - 1])
      throw std::invalid_argument(what + at(i) + ": passing must not decrease, got " +
                                  std::to_string(passing_fraction[i]) + " after " +
                                  std::to_string(passing_fraction[i - 1]));
  }
  if (passing_fraction.front() != 0.0)
    throw std::invalid_argument(what + "passing at the finest sieve must be 0 (sizes below it are "
                                "unknown), got " + std::to_string(passing_fraction.front()));
  if (passing_fraction.back() != 1.0)
    throw std::invalid_argument(what + "passing at the coarsest sieve must be 100 % (sizes above it "
                                "are unknown), got " + std::to_string(100.0 * passing_fraction.back()) + " %");
  return VolumeGradation(SieveTable{std::move(sieves_m), std::move(passing_fraction)});
}

VolumeGradation VolumeGradation::fuller(double min_diameter_m, double max_diameter_m, double exponent) {
  if (!(min_diameter_m > 0.0 && max_diameter_m > min_diameter_m))
    throw std::invalid_argument("Fuller gradation: need 0 < d_min < d_max, got d_min " +
                                std::to_string(min_diameter_m) + " m, d_max " + std::to_string(max_diameter_m) + " m");
  if (!(exponent > 0.0))
    throw std::invalid_argument("Fuller gradation: exponent must be positive, got " + std::to_string(exponent));
  return VolumeGradation(FullerLine{min_diameter_m, max_diameter_m, exponent});
}

double VolumeGradation::passing_fraction(double d) const {
  return std::visit(
      overloaded{
          [d](const SieveTable& t) {
            if (d <= t.sieves_m.front()) return 0.0;
            if (d >= t.sieves_m.back()) return 1.0;
            const auto upper = std::upper_bound(t.sieves_m.begin(), t.sieves_m.end(), d);
            const std::size_t k = static_cast<std::size_t>(upper - t.sieves_m.begin());
            const double w = (d - t.sieves_m[k - 1]) / (t.sieves_m[k] - t.sieves_m[k - 1]);
            return t.passing[k - 1] + w * (t.passing[k] - t.passing[k - 1]);
          },
          [d](const FullerLine& f) {
            if (d <= f.min_diameter_m) return 0.0;
            if (d >= f.max_diameter_m) return 1.0;
            const double floor = std::pow(f.min_diameter_m / f.max_diameter_m, f.exponent);
            return (std::pow(d / f.max_diameter_m, f.exponent) - floor) / (1.0 - floor);
          }},
      shape_);
}

double VolumeGradation::min_diameter_m() const {
  return std::visit(overloaded{[](const SieveTable& t) {
                                 std::size_t k = 0;
                                 while (k + 1 < t.passing.size() && t.passing[k + 1] == 0.0) ++k;
                                 return t.sieves_m[k];
                               },
                               [](const FullerLine& f) { return f.min_diameter_m; }},
                    shape_);
}

double VolumeGradation::max_diameter_m() const {
  return std::visit(overloaded{[](const SieveTable& t) {
                                 std::size_t k = 0;
                                 while (t.passing[k] < 1.0) ++k;
                                 return t.sieves_m[k];
                               },
                               [](const FullerLine& f) { return f.max_diameter_m; }},
                    shape_);
}

std::vector<double> VolumeGradation::breakpoints_m() const {
  const double lo = min_diameter_m(), hi = max_diameter_m();
  return std::visit(overloaded{[lo, hi](const SieveTable& t) {
                                 std::vector<double> points;
                                 for (double s : t.sieves_m)
                                   if (s >= lo && s <= hi) points.push_back(s);
                                 return points;
                               },
                               [lo, hi](const FullerLine&) { return std::vector<double>{lo, hi}; }},
                    shape_);
}

}  // namespace ugm
