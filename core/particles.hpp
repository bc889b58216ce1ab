#pragma once
// Particle state as structure-of-arrays: the force loop reads positions and radii of many
// particles at once, the integrator streams positions, velocities and forces (STYLE.md).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ugm {

struct Particles {
  std::vector<double> x, y, z;        // m
  std::vector<double> vx, vy, vz;     // m/s, at the half step (leapfrog)
  std::vector<double> fx, fy, fz;     // N, total contact force of the last evaluation
  std::vector<double> radius;         // m
  std::vector<double> mass;           // kg
  std::vector<double> youngs_modulus; // Pa, current (drops on fracture)
  std::vector<double> initial_modulus;// Pa
  std::vector<double> strength_factor;// N / m^(2-3/m): Weibull factor of the particle's quantile
  std::vector<std::uint8_t> fractured;     // has fractured at least once
  std::vector<std::uint8_t> may_fracture;  // can still fracture
  std::vector<int> fracture_count;

  std::size_t size() const { return x.size(); }
  void add(double px, double py, double pz, double r, double m, double modulus);
};

// The highest sphere top, m (0 for no spheres: the mould's floor).
double highest_top_m(const Particles& p);

}  // namespace ugm
