#include "core/porosity.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gsl/gsl_integration.h>

namespace ugm {

namespace {

// Area of the intersection of two circles of radii a, b with centres d apart.
double lens_area(double a, double b, double d) {
  if (d >= a + b) return 0.0;
  if (d <= std::abs(a - b)) return M_PI * std::min(a, b) * std::min(a, b);
  const double alpha = std::acos(std::clamp((d * d + a * a - b * b) / (2 * d * a), -1.0, 1.0));
  const double beta = std::acos(std::clamp((d * d + b * b - a * a) / (2 * d * b), -1.0, 1.0));
  return a * a * (alpha - std::sin(2 * alpha) / 2) + b * b * (beta - std::sin(2 * beta) / 2);
}

struct SliceParams {
  double sphere_radius, centre_distance, cylinder_radius;
};

double slice_area(double z, void* params) {
  const auto* s = static_cast<const SliceParams*>(params);
  const double circle = std::sqrt(std::max(0.0, s->sphere_radius * s->sphere_radius - z * z));
  return lens_area(circle, s->cylinder_radius, s->centre_distance);
}

}  // namespace

double sphere_volume_inside_cylinder(double sphere_radius, double centre_distance, double cylinder_radius) {
  if (centre_distance + sphere_radius <= cylinder_radius) return 4.0 / 3.0 * M_PI * std::pow(sphere_radius, 3);
  if (centre_distance - sphere_radius >= cylinder_radius) return 0.0;
  // Fixed-order Gauss-Legendre on the slices (GSL), split where the slice circle starts or stops
  // crossing the cylinder (|a - d| and a + d): the lens area has kinks there.
  static constexpr std::size_t order = 32;
  gsl_integration_glfixed_table* table = gsl_integration_glfixed_table_alloc(order);
  SliceParams params{sphere_radius, centre_distance, cylinder_radius};
  gsl_function f{&slice_area, &params};
  std::vector<double> cuts = {0.0, sphere_radius};
  for (double circle : {std::abs(cylinder_radius - centre_distance), cylinder_radius + centre_distance})
    if (circle < sphere_radius) cuts.push_back(std::sqrt(sphere_radius * sphere_radius - circle * circle));
  std::sort(cuts.begin(), cuts.end());
  double half = 0.0;  // the slices are symmetric in z
  for (std::size_t k = 1; k < cuts.size(); ++k)
    if (cuts[k] > cuts[k - 1]) half += gsl_integration_glfixed(&f, cuts[k - 1], cuts[k], table);
  gsl_integration_glfixed_table_free(table);
  return 2.0 * half;
}

PorosityMeasurement measure_porosity(const Particles& p, double mould_radius_m, double radius_fraction, std::optional<double> top_m) {
  const double region_radius = radius_fraction * mould_radius_m;
  const double top = top_m ? *top_m : highest_top_m(p);
  double solid = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // The plate and the top bound every sphere already (z - r >= ~0, z + r <= top, up to the
    // overlap with the surface given).
    solid += sphere_volume_inside_cylinder(p.radius[i], std::hypot(p.x[i], p.y[i]), region_radius);
  }
  const double region = M_PI * region_radius * region_radius * top;
  return {1.0 - solid / region, top, region, solid};
}

}  // namespace ugm
