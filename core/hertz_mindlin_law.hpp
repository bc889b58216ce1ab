#pragma once
// The Hertz-Mindlin contact that LIGGGHTS calls `model hertz tangential history` (LAMMPS:
// `granular hertz/material ... damping tsuji tangential mindlin`), the law both peers run in
// ../shared/peers/. It is not the paper's law (MODEL.md §3-4 has an asperity regime, plasticity and
// no viscous damping): it exists so that our engine can be checked against theirs on one packing,
// law for law (bench/compare_liggghts_hertz.sh).
//
//   normal:     F_N = kn d - gamma_n v_n,   kn = 4/3 E* sqrt(R* d),  gamma_n = 2 sqrt(5/6) |beta| sqrt(Sn m*)
//               with Sn = 2 E* sqrt(R* d), beta = ln e / sqrt(ln^2 e + pi^2); F_N may turn negative
//               (LIGGGHTS's default: no limitForce).
//   tangential: the shear displacement s accumulates v_t dt and is projected into the tangent plane;
//               F_t = -kt s - gamma_t v_t with kt = St = 8 G* sqrt(R* d); when kt|s| exceeds mu|F_N|
//               the spring force is capped at mu|F_N|, s is shortened to match and the damping is
//               dropped (LIGGGHTS's rule; LAMMPS caps spring and damping together).

#include <Eigen/Core>

namespace ugm {

struct HertzMindlinResponse {
  double normal_force_N;               // elastic plus damping, on the first body along the normal
  Eigen::Vector3d tangential_force_N;  // on the first body
  Eigen::Vector3d shear_m;             // the shear displacement to keep for the next step
  bool sliding;
};

class HertzMindlinLaw {
 public:
  // E* and G* as in contact_pair.hpp (effective_modulus, effective_shear_modulus); m* = m1 m2 /
  // (m1 + m2), or the particle's mass against a wall; e in (0, 1].
  HertzMindlinLaw(double effective_radius_m, double effective_modulus_Pa, double effective_shear_modulus_Pa,
                  double effective_mass_kg, double restitution, double friction_coefficient);

  double effective_radius_m() const { return effective_radius_m_; }
  // kn d = kp d^1.5: the Hertz force, with kp = 4/3 E* sqrt(R*).
  double kp() const { return kp_; }

  // One step of a contact with overlap d > 0. `unit_normal` points from the second body to the
  // first; `relative_velocity` is the first body's minus the second's (rotations are locked, so no
  // spin term); `shear_m` is the displacement kept from the last step (zero for a new contact).
  HertzMindlinResponse evaluate(double overlap_m, const Eigen::Vector3d& unit_normal,
                                const Eigen::Vector3d& relative_velocity_m_per_s, double dt_s,
                                const Eigen::Vector3d& shear_m) const;

  // Energy stored in the springs: (2/5) kp d^2.5 normal, kt |s|^2 / 2 tangential.
  double elastic_energy_J(double overlap_m, const Eigen::Vector3d& shear_m) const;

 private:
  double effective_radius_m_;
  double kp_;                   // 4/3 E* sqrt(R*)
  double shear_factor_;         // kt = shear_factor sqrt(d): 8 G* sqrt(R*)
  double normal_damping_;       // gamma_n = normal_damping d^(1/4)
  double tangential_damping_;   // gamma_t = tangential_damping d^(1/4)
  double friction_coefficient_;
};

// beta of the restitution coefficient e: ln e / sqrt(ln^2 e + pi^2), negative for e < 1, 0 for e = 1.
double restitution_beta(double restitution);

}  // namespace ugm
