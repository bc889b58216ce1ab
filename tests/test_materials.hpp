#pragma once
// The materials and shapes the contact-law and engine tests share: MODEL.md's granite
// (E 45 GPa, nu 0.15, 2650 kg/m3) and the mould's steel, and the z axis as a contact normal.

#include <cmath>

#include <Eigen/Core>

#include "core/contact_pair.hpp"

namespace ugm::test {

inline const ElasticSolid granite{45e9, 0.15};
inline const ElasticSolid steel{200e9, 0.3};
inline constexpr double granite_density_kg_m3 = 2650.0;
inline double granite_sphere_mass_kg(double radius_m) { return granite_density_kg_m3 * 4.0 / 3.0 * M_PI * radius_m * radius_m * radius_m; }
inline const Eigen::Vector3d z_normal(0, 0, 1);

}  // namespace ugm::test
