#pragma once
// Porosity of a packing in the mould, measured as MODEL.md §7 says: within a fraction of the mould
// radius (0.9 by default, to leave out the wall effect), from the plate to the top of the packing.

#include <optional>

#include "core/particles.hpp"

namespace ugm {

struct PorosityMeasurement {
  double porosity;
  double top_m;               // the surface given, else max(z + r): the top of the packing
  double region_volume_m3;
  double solid_volume_m3;     // sphere volume inside the region, exact up to the slicing
};

// top_m: the surface to measure to (a plate resting on the specimen, the head at the preload);
// none: the highest sphere top.
PorosityMeasurement measure_porosity(const Particles& particles, double mould_radius_m,
                                     double radius_fraction = 0.9, std::optional<double> top_m = std::nullopt);

// Volume of a sphere (centre at distance `centre_distance` from the axis) inside the infinite
// cylinder of radius `cylinder_radius` about the axis; slices of the lens area, Gauss-Legendre.
double sphere_volume_inside_cylinder(double sphere_radius, double centre_distance, double cylinder_radius);

}  // namespace ugm
