#include "core/fragment_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ugm {

void NextSmallerSieveFragments::add_fragments(const SieveSet& sieves, double diameter_m,
                                              SieveAnalysis& analysis) const {
  const std::size_t parent_class = sieves.size_class(diameter_m);
  const std::size_t fragment_class = parent_class == 0 ? 0 : parent_class - 1;
  analysis.class_volume_m3.at(fragment_class) += M_PI / 6.0 * diameter_m * diameter_m * diameter_m;
}

SieveAnalysis sieve_after_fracture(const SieveSet& sieves, const std::vector<double>& diameters_m,
                                   const std::vector<bool>& fractured, const FragmentModel& fragments) {
  if (diameters_m.size() != fractured.size())
    throw std::invalid_argument("sieve_after_fracture: " + std::to_string(diameters_m.size()) +
                                " diameters but " + std::to_string(fractured.size()) + " fracture flags");
  SieveAnalysis analysis{std::vector<double>(sieves.class_count(), 0.0)};
  for (std::size_t i = 0; i < diameters_m.size(); ++i) {
    const double d = diameters_m[i];
    if (fractured[i])
      fragments.add_fragments(sieves, d, analysis);
    else
      analysis.class_volume_m3[sieves.size_class(d)] += M_PI / 6.0 * d * d * d;
  }
  return analysis;
}

}  // namespace ugm
