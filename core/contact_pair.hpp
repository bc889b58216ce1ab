#pragma once
// The geometry and elasticity a contact law needs of the two bodies in touch (MODEL.md §3).

#include <limits>

namespace ugm {

struct ElasticSolid {
  double youngs_modulus_Pa;
  double poisson_ratio;
};

// A rigid wall: infinite modulus, so it adds nothing to the effective compliance. The paper's
// walls are 200x stiffer than the particles; MODEL.md §3 treats them as rigid.
inline constexpr double rigid_wall_modulus_Pa = std::numeric_limits<double>::infinity();

// R0 = (1/R1 + 1/R2)^-1 (MODEL.md §3).
double effective_radius(double radius1_m, double radius2_m);

// R0 = R against a wall: the concave mould is treated as flat at the contact (MODEL.md decision).
inline double effective_radius_against_wall(double radius_m) { return radius_m; }

// E_eff = ((1-v1^2)/E1 + (1-v2^2)/E2)^-1.
double effective_modulus(const ElasticSolid& a, const ElasticSolid& b);

// Against a rigid wall E_eff = E/(1-v^2).
double effective_modulus_against_wall(const ElasticSolid& particle);

// G* = (2(2-v1)(1+v1)/E1 + 2(2-v2)(1+v2)/E2)^-1: the shear modulus of the Hertz-Mindlin law
// (hertz_mindlin_law.hpp), as LIGGGHTS and LAMMPS define it. A rigid body adds nothing.
double effective_shear_modulus(const ElasticSolid& a, const ElasticSolid& b);

}  // namespace ugm
