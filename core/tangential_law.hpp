#pragma once
// Tangential contact law of MODEL.md §4 (the paper's eqs. 12-14): Mindlin stiffness that grows
// with the normal force, an incremental elastic force, the Agnolin-Roux rescaling that keeps a
// softening spring from creating energy, and the Coulomb cap.

#include <Eigen/Core>

#include <cmath>

namespace ugm {

// What the law carries from one step to the next at one contact.
struct TangentialHistory {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();  // stored elastic Ft, on the first body
  double stiffness_N_per_m = 0.0;                     // ks of the step that produced it
};

struct TangentialResponse {
  TangentialHistory history;  // history.force_N is the tangential force to apply this step
  bool sliding;               // the Coulomb cap was active
};

class TangentialLaw {
 public:
  TangentialLaw(double poisson_ratio, double friction_coefficient);

  double friction_coefficient() const { return friction_coefficient_; }

  // eq. 13: ks = [2(1-v)/(2-v)] * 1.5 * kp^(2/3) * F_N^(1/3). Takes kp^(2/3), which a contact
  // keeps (NormalLaw::kp_two_thirds), so the hot loop pays one cube root, not three.
  double stiffness(double kp_two_thirds, double normal_force_N) const;

  // One step. `unit_normal` points from the second body to the first; `displacement_increment_m` is
  // the motion of the first body's contact point relative to the second's during the step (only
  // its tangential part is used: rotations are locked, so this is relative translation).
  TangentialResponse update(const TangentialHistory& previous, const Eigen::Vector3d& unit_normal,
                            const Eigen::Vector3d& displacement_increment_m, double kp_two_thirds,
                            double normal_force_N) const;
  // The same step given kp^(2/3) F_N^(1/3) directly (NormalResponse::mindlin_base).
  TangentialResponse update_from_base(const TangentialHistory& previous, const Eigen::Vector3d& unit_normal,
                                      const Eigen::Vector3d& displacement_increment_m, double mindlin_base,
                                      double normal_force_N) const;

 private:
  double mindlin_factor_;  // 2(1-v)/(2-v) * 1.5
  double friction_coefficient_;
};

// Elastic energy stored in a tangential spring, |Ft|^2 / (2 ks); zero for an unloaded spring.
double tangential_elastic_energy_J(const TangentialHistory& history);

// The step, here so the engine's pair and wall loops inline it.
inline TangentialResponse TangentialLaw::update_from_base(const TangentialHistory& previous, const Eigen::Vector3d& unit_normal,
                                                          const Eigen::Vector3d& displacement_increment_m, double mindlin_base,
                                                          double normal_force_N) const {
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

}  // namespace ugm
