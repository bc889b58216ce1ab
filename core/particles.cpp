#include "core/particles.hpp"

#include <algorithm>

namespace ugm {

void Particles::add(double px, double py, double pz, double r, double m, double modulus) {
  x.push_back(px), y.push_back(py), z.push_back(pz);
  vx.push_back(0.0), vy.push_back(0.0), vz.push_back(0.0);
  fx.push_back(0.0), fy.push_back(0.0), fz.push_back(0.0);
  radius.push_back(r);
  mass.push_back(m);
  youngs_modulus.push_back(modulus);
  initial_modulus.push_back(modulus);
  strength_factor.push_back(0.0);  // unbreakable until strengths are assigned
  fractured.push_back(0);
  may_fracture.push_back(0);
  fracture_count.push_back(0);
}

double highest_top_m(const Particles& p) {
  double top = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.z[i] + p.radius[i]);
  return top;
}

}  // namespace ugm
