#include "core/normal_law.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ugm {

using normal_law_detail::pow_three_halves;
using normal_law_detail::pow_two_thirds;

NormalLaw::NormalLaw(double effective_radius_m, double effective_modulus_Pa,
                     const NormalLawConstants& constants)
    : effective_radius_m_(effective_radius_m) {
  if (!(effective_radius_m > 0.0))
    throw std::invalid_argument("NormalLaw: effective radius must be positive");
  if (!(effective_modulus_Pa > 0.0))
    throw std::invalid_argument("NormalLaw: effective modulus must be positive");
  const double radius_scale = effective_radius_m / constants.reference_radius_m;
  kp_ = 4.0 / 3.0 * effective_modulus_Pa * std::sqrt(effective_radius_m);  // eq. 8
  kp_two_thirds_ = pow_two_thirds(kp_);
  asperity_overlap_m_ = constants.asperity_overlap_m;                       // eq. 4
  asperity_force_N_ = constants.asperity_force_N * radius_scale;            // eq. 5
  asperity_slope_N_per_m_ = asperity_force_N_ / asperity_overlap_m_;
  hertz_offset_m_ = asperity_overlap_m_ - pow_two_thirds(asperity_force_N_ / kp_);  // eq. 7
  plastic_overlap_m_ = constants.plastic_onset_overlap_m * radius_scale + asperity_overlap_m_;
  const double hertz_depth_at_plastic = plastic_overlap_m_ - hertz_offset_m_;
  plastic_onset_force_N_ = kp_ * pow_three_halves(hertz_depth_at_plastic);
  // eq. 10: the plastic line is tangent to the Hertz curve at hL (slope continuity).
  plastic_slope_N_per_m_ = 1.5 * kp_ * std::sqrt(hertz_depth_at_plastic);
}

double NormalLaw::elastic_energy_J(double overlap_m, NormalHistory history) const {
  if (overlap_m <= 0.0) return 0.0;
  const double reached = std::max(overlap_m, history.max_overlap_m);
  const double permanent = permanent_overlap(reached);
  if (permanent <= 0.0) return 0.5 * asperity_slope_N_per_m_ * overlap_m * overlap_m;
  if (overlap_m <= permanent) return 0.0;
  const double depth = overlap_m - permanent;
  return 0.4 * kp_ * depth * depth * std::sqrt(depth);
}

}  // namespace ugm
