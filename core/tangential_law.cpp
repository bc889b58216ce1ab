#include "core/tangential_law.hpp"

#include <cmath>
#include <stdexcept>

namespace ugm {

TangentialLaw::TangentialLaw(double poisson_ratio, double friction_coefficient)
    : mindlin_factor_(2.0 * (1.0 - poisson_ratio) / (2.0 - poisson_ratio) * 1.5),
      friction_coefficient_(friction_coefficient) {
  if (!(poisson_ratio >= 0.0 && poisson_ratio < 0.5))
    throw std::invalid_argument("TangentialLaw: Poisson ratio must lie in [0, 0.5)");
  if (!(friction_coefficient >= 0.0))
    throw std::invalid_argument("TangentialLaw: friction coefficient must be >= 0");
}

double TangentialLaw::stiffness(double kp_two_thirds, double normal_force_N) const {
  if (normal_force_N <= 0.0) return 0.0;
  return mindlin_factor_ * kp_two_thirds * std::cbrt(normal_force_N);
}

TangentialResponse TangentialLaw::update(const TangentialHistory& previous,
                                         const Eigen::Vector3d& unit_normal,
                                         const Eigen::Vector3d& displacement_increment_m, double kp_two_thirds,
                                         double normal_force_N) const {
  const double base = normal_force_N > 0.0 ? kp_two_thirds * std::cbrt(normal_force_N) : 0.0;
  return update_from_base(previous, unit_normal, displacement_increment_m, base, normal_force_N);
}

TangentialResponse TangentialLaw::update_from_base(const TangentialHistory& previous,
                                                   const Eigen::Vector3d& unit_normal,
                                                   const Eigen::Vector3d& displacement_increment_m,
                                                   double mindlin_base, double normal_force_N) const {
  // The contact plane turns with the particles: bring the stored force into the current plane,
  // keeping its magnitude (a rotation, not a projection that would shrink it).
  Eigen::Vector3d force = previous.force_N;
  const double stored_magnitude = force.norm();
  force -= force.dot(unit_normal) * unit_normal;
  const double in_plane_magnitude = force.norm();
  if (in_plane_magnitude > 0.0) force *= stored_magnitude / in_plane_magnitude;

  const double ks = normal_force_N > 0.0 ? mindlin_factor_ * mindlin_base : 0.0;
  // Agnolin & Roux (2007): a softening spring keeps its stored displacement, not its force, so the
  // force falls with ks and unloading releases energy instead of creating it.
  if (ks < previous.stiffness_N_per_m) force *= ks / previous.stiffness_N_per_m;

  const Eigen::Vector3d tangential_increment =
      displacement_increment_m - displacement_increment_m.dot(unit_normal) * unit_normal;
  force -= ks * tangential_increment;  // eq. 12, incrementally

  const double strength = friction_coefficient_ * normal_force_N;  // eq. 14
  const double magnitude = force.norm();
  const bool sliding = magnitude > strength;
  if (sliding) force *= (magnitude > 0.0 ? strength / magnitude : 0.0);
  return {TangentialHistory{force, ks}, sliding};
}

double tangential_elastic_energy_J(const TangentialHistory& history) {
  if (history.stiffness_N_per_m <= 0.0) return 0.0;
  return history.force_N.squaredNorm() / (2.0 * history.stiffness_N_per_m);
}

}  // namespace ugm
