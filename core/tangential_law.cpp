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

double tangential_elastic_energy_J(const TangentialHistory& history) {
  if (history.stiffness_N_per_m <= 0.0) return 0.0;
  return history.force_N.squaredNorm() / (2.0 * history.stiffness_N_per_m);
}

}  // namespace ugm
