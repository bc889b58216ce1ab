#include "core/stiffness_bound.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ugm {

ContactStiffnessBound max_contact_stiffness(const NormalLaw& normal, const TangentialLaw& tangential,
                                            double force_bound_N) {
  if (!(force_bound_N > 0.0))
    throw std::invalid_argument("max_contact_stiffness: force bound must be positive");
  const double loading_max = std::max(normal.asperity_force_N() / normal.asperity_overlap_m(),
                                      normal.plastic_slope_N_per_m());
  const double kp_cbrt = std::cbrt(normal.kp());
  const double unloading_top = 1.5 * kp_cbrt * kp_cbrt * std::cbrt(force_bound_N);
  return {std::max(loading_max, unloading_top), tangential.stiffness(normal.kp_two_thirds(), force_bound_N)};
}

}  // namespace ugm
