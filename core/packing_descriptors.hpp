#pragma once
// Descriptors of a prepared packing, for the anatomy of specimen-to-specimen scatter (issue 14):
// how far its top stands out of its surface and how many contacts hold it together.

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

PackingDescriptors describe_packing(const Packing& packing);

}  // namespace ugm
