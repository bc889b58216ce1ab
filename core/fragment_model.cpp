#include "core/fragment_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ugm {

void NextSmallerSieveFragments::add_fragments(const SieveSet&, std::size_t parent_class, double volume_m3, SieveAnalysis& analysis) const {
  const std::size_t fragment_class = parent_class == 0 ? 0 : parent_class - 1;
  analysis.class_volume_m3.at(fragment_class) += volume_m3;
}

SieveAnalysis sieve_after_fracture(const SieveSet& sieves, const std::vector<double>& diameters_m,
                                   const std::vector<int>& fracture_counts, const FragmentModel& fragments) {
  if (diameters_m.size() != fracture_counts.size())
    throw std::invalid_argument("sieve_after_fracture: " + std::to_string(diameters_m.size()) +
                                " diameters but " + std::to_string(fracture_counts.size()) + " fracture flags");
  SieveAnalysis analysis{std::vector<double>(sieves.class_count(), 0.0)};
  for (std::size_t i = 0; i < diameters_m.size(); ++i) {
    const double d = diameters_m[i];
    const double volume = M_PI / 6.0 * d * d * d;
    const std::size_t own = sieves.size_class(d);
    const int k = fracture_counts[i];
    if (k <= 0) {
      analysis.class_volume_m3[own] += volume;
    } else if (static_cast<std::size_t>(k - 1) >= own) {
      analysis.class_volume_m3[0] += volume;
    } else {
      fragments.add_fragments(sieves, own - static_cast<std::size_t>(k - 1), volume, analysis);
    }
  }
  return analysis;
}

SieveAnalysis sieve_after_fracture(const SieveSet& sieves, const std::vector<double>& diameters_m,
                                   const std::vector<bool>& fractured, const FragmentModel& fragments) {
  std::vector<int> counts;
  for (bool f : fractured) counts.push_back(f ? 1 : 0);
  return sieve_after_fracture(sieves, diameters_m, counts, fragments);
}

}  // namespace ugm
