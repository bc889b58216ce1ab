#include "core/sieve_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ugm {

SieveSet::SieveSet(std::vector<double> openings_m) : openings_m_(std::move(openings_m)) {
  if (openings_m_.empty()) throw std::invalid_argument("SieveSet: at least one sieve is needed");
  for (std::size_t i = 0; i < openings_m_.size(); ++i) {
    if (!(openings_m_[i] > 0.0))
      throw std::invalid_argument("SieveSet: opening " + std::to_string(i) + " must be positive, got " +
                                  std::to_string(openings_m_[i]) + " m");
    if (i > 0 && !(openings_m_[i] > openings_m_[i - 1]))
      throw std::invalid_argument("SieveSet: openings must increase strictly; opening " +
                                  std::to_string(i) + " is " + std::to_string(openings_m_[i]) +
                                  " m after " + std::to_string(openings_m_[i - 1]) + " m");
  }
}

SieveSet SieveSet::paper_default() {
  return SieveSet({0.063e-3, 0.125e-3, 0.25e-3, 0.5e-3, 1e-3, 2e-3, 4e-3, 8e-3, 11.2e-3, 16e-3, 22.4e-3});
}

std::size_t SieveSet::size_class(double diameter_m) const {
  return static_cast<std::size_t>(
      std::upper_bound(openings_m_.begin(), openings_m_.end(), diameter_m) - openings_m_.begin());
}

double SieveAnalysis::total() const {
  return std::accumulate(class_volume_m3.begin(), class_volume_m3.end(), 0.0);
}

std::vector<double> SieveAnalysis::retained_percent() const {
  const double sum = total();
  if (!(sum > 0.0)) throw std::invalid_argument("SieveAnalysis: no material to express in percent");
  std::vector<double> percent(class_volume_m3.size());
  std::transform(class_volume_m3.begin(), class_volume_m3.end(), percent.begin(),
                 [sum](double v) { return 100.0 * v / sum; });
  return percent;
}

SieveAnalysis sieve_spheres(const SieveSet& sieves, const std::vector<double>& diameters_m) {
  SieveAnalysis analysis{std::vector<double>(sieves.class_count(), 0.0)};
  for (double d : diameters_m) analysis.class_volume_m3[sieves.size_class(d)] += M_PI / 6.0 * d * d * d;
  return analysis;
}

double breakage_index_percent(const std::vector<double>& retained_before_percent,
                              const std::vector<double>& retained_after_percent) {
  if (retained_before_percent.size() != retained_after_percent.size())
    throw std::invalid_argument("breakage_index_percent: before has " +
                                std::to_string(retained_before_percent.size()) + " classes, after has " +
                                std::to_string(retained_after_percent.size()));
  double index = 0.0;
  for (std::size_t i = 0; i < retained_before_percent.size(); ++i)
    index += std::max(0.0, retained_after_percent[i] - retained_before_percent[i]);
  return index;
}

}  // namespace ugm
