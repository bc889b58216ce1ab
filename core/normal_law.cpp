#include "core/normal_law.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ugm {

namespace {
double pow_three_halves(double x) { return x * std::sqrt(x); }
double pow_two_thirds(double x) {
  const double c = std::cbrt(x);
  return c * c;
}
}  // namespace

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

double NormalLaw::loading_force(double overlap_m) const {
  if (overlap_m <= 0.0) return 0.0;
  if (overlap_m <= asperity_overlap_m_) return asperity_slope_N_per_m_ * overlap_m;  // eq. 4
  if (overlap_m <= plastic_overlap_m_)
    return kp_ * pow_three_halves(overlap_m - hertz_offset_m_);  // eq. 6
  return plastic_onset_force_N_ + plastic_slope_N_per_m_ * (overlap_m - plastic_overlap_m_);  // eq. 10
}

double NormalLaw::loading_stiffness(double overlap_m) const {
  if (overlap_m <= 0.0) return 0.0;
  if (overlap_m < asperity_overlap_m_) return asperity_slope_N_per_m_;
  if (overlap_m <= plastic_overlap_m_) return 1.5 * kp_ * std::sqrt(overlap_m - hertz_offset_m_);
  return plastic_slope_N_per_m_;
}

double NormalLaw::permanent_overlap(double max_overlap_m) const {
  return max_overlap_m - pow_two_thirds(loading_force(max_overlap_m) / kp_);
}

NormalResponse NormalLaw::evaluate(double overlap_m, NormalHistory history) const {
  if (overlap_m <= 0.0) return {0.0, 0.0, NormalHistory{}, true, 0.0};
  auto off_hertz = [this](double force) { return kp_two_thirds_ * std::cbrt(force); };
  if (overlap_m >= history.max_overlap_m) {
    const NormalHistory reached{overlap_m};
    if (overlap_m <= asperity_overlap_m_) {
      const double force = asperity_slope_N_per_m_ * overlap_m;  // eq. 4
      return {force, asperity_slope_N_per_m_, reached, true, off_hertz(force)};
    }
    if (overlap_m <= plastic_overlap_m_) {
      const double depth = overlap_m - hertz_offset_m_;
      const double root = std::sqrt(depth);
      return {kp_ * depth * root, 1.5 * kp_ * root, reached, true, kp_ * root};  // eq. 6
    }
    const double force = plastic_onset_force_N_ + plastic_slope_N_per_m_ * (overlap_m - plastic_overlap_m_);  // eq. 10
    return {force, plastic_slope_N_per_m_, reached, true, off_hertz(force)};
  }
  const double permanent = permanent_overlap(history.max_overlap_m);
  if (permanent <= 0.0) {
    // Only inside the asperity regime: the contact is reversible and follows the loading line.
    const double force = loading_force(overlap_m);
    return {force, loading_stiffness(overlap_m), history, true, off_hertz(force)};
  }
  if (overlap_m <= permanent) return {0.0, 0.0, history, false, 0.0};
  const double depth = overlap_m - permanent;
  const double root = std::sqrt(depth);
  return {kp_ * depth * root, 1.5 * kp_ * root, history, false, kp_ * root};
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
