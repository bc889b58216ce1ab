#pragma once
// Descriptors of a prepared packing, for the anatomy of specimen-to-specimen scatter (issue 14):
// how far its top stands out of its surface and how many contacts hold it together.

#include <map>
#include <utility>
#include <vector>

#include "core/specimen.hpp"

namespace ugm {

struct PackingDescriptors {
  // Highest sphere top above the median surface, the surface being the highest top in each
  // 25 x 25 mm column of the plan (columns holding a sphere centre): the few loose spheres a head
  // meets first.
  double top_protrusion_m = 0.0;
  double median_surface_m = 0.0;
  // Particle-particle contacts (overlapping pairs) per particle; walls not counted.
  double coordination_number = 0.0;
};

inline constexpr double surface_column_width_m = 25e-3;

// The surface both the descriptors and the strike-off (core/strike_off) see: the highest sphere
// top in each 25 x 25 mm column of the plan that holds a sphere centre, and its median.
using SurfaceColumn = std::pair<long, long>;
SurfaceColumn surface_column_of(double x_m, double y_m);
std::map<SurfaceColumn, double> column_tops(const std::vector<double>& x_m, const std::vector<double>& y_m, const std::vector<double>& z_m,
                                            const std::vector<double>& radius_m);
double median_surface(const std::map<SurfaceColumn, double>& column_tops);  // 0 when empty

PackingDescriptors describe_packing(const Packing& packing);

}  // namespace ugm
