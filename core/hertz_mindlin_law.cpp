#include "core/hertz_mindlin_law.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ugm {

double restitution_beta(double restitution) {
  if (!(restitution > 0.0 && restitution <= 1.0))
    throw std::invalid_argument("Hertz-Mindlin law: restitution coefficient " + std::to_string(restitution) + "; (0, 1] expected");
  const double log_e = std::log(restitution);
  return log_e / std::sqrt(log_e * log_e + M_PI * M_PI);
}

HertzMindlinLaw::HertzMindlinLaw(double effective_radius_m, double effective_modulus_Pa, double effective_shear_modulus_Pa,
                                 double effective_mass_kg, double restitution, double friction_coefficient)
    : effective_radius_m_(effective_radius_m), friction_coefficient_(friction_coefficient) {
  if (!(effective_radius_m > 0.0 && effective_modulus_Pa > 0.0 && effective_shear_modulus_Pa > 0.0 && effective_mass_kg > 0.0))
    throw std::invalid_argument("Hertz-Mindlin law: R*, E*, G* and m* must be positive");
  const double sqrt_radius = std::sqrt(effective_radius_m);
  kp_ = 4.0 / 3.0 * effective_modulus_Pa * sqrt_radius;
  shear_factor_ = 8.0 * effective_shear_modulus_Pa * sqrt_radius;
  // 2 sqrt(5/6) |beta| sqrt(S m*), with S = (2 E* or 8 G*) sqrt(R*) sqrt(d): the d^(1/4) is taken per step.
  const double damping = 2.0 * std::sqrt(5.0 / 6.0) * std::abs(restitution_beta(restitution));
  normal_damping_ = damping * std::sqrt(2.0 * effective_modulus_Pa * sqrt_radius * effective_mass_kg);
  tangential_damping_ = damping * std::sqrt(shear_factor_ * effective_mass_kg);
}

HertzMindlinResponse HertzMindlinLaw::evaluate(double overlap_m, const Eigen::Vector3d& unit_normal,
                                               const Eigen::Vector3d& relative_velocity_m_per_s, double dt_s,
                                               const Eigen::Vector3d& shear_m) const {
  const double sqrt_overlap = std::sqrt(overlap_m);
  const double fourth_root = std::sqrt(sqrt_overlap);
  const double normal_velocity = relative_velocity_m_per_s.dot(unit_normal);  // < 0 while approaching
  HertzMindlinResponse r;
  r.normal_force_N = kp_ * sqrt_overlap * overlap_m - normal_damping_ * fourth_root * normal_velocity;

  const Eigen::Vector3d tangential_velocity = relative_velocity_m_per_s - normal_velocity * unit_normal;
  Eigen::Vector3d shear = shear_m + tangential_velocity * dt_s;
  shear -= shear.dot(unit_normal) * unit_normal;  // the tangent plane turns with the contact
  const double kt = shear_factor_ * sqrt_overlap;
  const double spring = kt * shear.norm();
  const double limit = friction_coefficient_ * std::abs(r.normal_force_N);
  r.sliding = spring > limit;
  if (r.sliding) {  // spring > limit >= 0: cut back to the cap, and the kept shear with it
    r.tangential_force_N = -kt * shear * (limit / spring);
    shear = -r.tangential_force_N / kt;
  } else {
    r.tangential_force_N = -kt * shear - tangential_damping_ * fourth_root * tangential_velocity;
  }
  r.shear_m = shear;
  return r;
}

double HertzMindlinLaw::elastic_energy_J(double overlap_m, const Eigen::Vector3d& shear_m) const {
  if (!(overlap_m > 0.0)) return 0.0;
  const double sqrt_overlap = std::sqrt(overlap_m);
  return 0.4 * kp_ * sqrt_overlap * overlap_m * overlap_m + 0.5 * shear_factor_ * sqrt_overlap * shear_m.squaredNorm();
}

}  // namespace ugm
