#pragma once
// The number distribution of particle sizes implied by a volume gradation (MODEL.md §7, the
// paper's eqs. 22-26), and sampling diameters from it.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/seeded_random.hpp"
#include "core/volume_gradation.hpp"

namespace ugm {

class NumberDistribution {
 public:
  // Tabulates eq. 26, G_N(d) = beta [G_V(d)/d^3 + 3 Int_{dmin}^{d} G_V(p)/p^4 dp], on a geometric
  // grid of `grid_points` nodes (plus the gradation's breakpoints), each segment's integral by GSL's
  // adaptive Gauss-Kronrod quadrature. (eq. 26 is written in r; the factor 2^3 goes into beta.)
  explicit NumberDistribution(const VolumeGradation& gradation, std::size_t grid_points = 8192);

  double cumulative(double diameter_m) const;   // G_N(d), number fraction finer than d
  double diameter_at(double quantile) const;    // inverse of G_N, linear between nodes
  double mean_particle_volume_m3() const;       // E[pi d^3 / 6] = (pi/6) / (unnormalised G_N(dmax))
  double min_diameter_m() const { return diameters_m_.front(); }
  double max_diameter_m() const { return diameters_m_.back(); }

 private:
  std::vector<double> diameters_m_;
  std::vector<double> cumulative_;
  double mean_particle_volume_m3_;
};

enum class SizeSampling {
  // Plain inverse-transform draws: each diameter independent. The volume on the coarse sieves then
  // scatters by a few percentage points at specimen sizes (about 160 of 15 000 particles carry
  // a quarter of the volume of a 2-16 mm Fuller specimen).
  independent,
  // One draw in each of n equal-probability strata, u_i = (i + U_i)/n, then shuffled. A lab
  // specimen is weighed out fraction by fraction to its gradation; this is the DEM equivalent.
  stratified,
};

// The most particles a specimen may have: 13x the paper's dense specimen (about 15 000), what one
// machine can simulate in memory and time. The loader refuses experiments beyond it by name;
// drawing more throws (never a bad_alloc or a crash on any finite mass).
inline constexpr std::size_t max_dem_particles = 200000;

std::vector<double> sample_diameters(const NumberDistribution& distribution, std::size_t count,
                                     SeededRandom& random, SizeSampling sampling = SizeSampling::stratified);

// How many particles make a solid volume: round(V / E[v]).
std::size_t particle_count_for_solid_volume(const NumberDistribution& distribution, double solid_volume_m3);

}  // namespace ugm
