#pragma once
// Tangential contact law of MODEL.md §4 (the paper's eqs. 12-14): Mindlin stiffness that grows
// with the normal force, an incremental elastic force, the Agnolin-Roux rescaling that keeps a
// softening spring from creating energy, and the Coulomb cap.

#include <Eigen/Core>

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

}  // namespace ugm
