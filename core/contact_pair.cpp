#include "core/contact_pair.hpp"

#include <stdexcept>

namespace ugm {

double effective_radius(double radius1_m, double radius2_m) {
  if (!(radius1_m > 0.0) || !(radius2_m > 0.0))
    throw std::invalid_argument("effective_radius: radii must be positive");
  return radius1_m * radius2_m / (radius1_m + radius2_m);
}

namespace {
double compliance(const ElasticSolid& solid) {
  if (!(solid.youngs_modulus_Pa > 0.0))
    throw std::invalid_argument("effective_modulus: Young's modulus must be positive");
  return (1.0 - solid.poisson_ratio * solid.poisson_ratio) / solid.youngs_modulus_Pa;
}
}  // namespace

double effective_modulus(const ElasticSolid& a, const ElasticSolid& b) {
  return 1.0 / (compliance(a) + compliance(b));
}

double effective_modulus_against_wall(const ElasticSolid& particle) {
  return 1.0 / compliance(particle);
}

double effective_shear_modulus(const ElasticSolid& a, const ElasticSolid& b) {
  auto shear_compliance = [](const ElasticSolid& s) {
    if (!(s.youngs_modulus_Pa > 0.0)) throw std::invalid_argument("effective_shear_modulus: Young's modulus must be positive");
    return 2.0 * (2.0 - s.poisson_ratio) * (1.0 + s.poisson_ratio) / s.youngs_modulus_Pa;
  };
  return 1.0 / (shear_compliance(a) + shear_compliance(b));
}

}  // namespace ugm
