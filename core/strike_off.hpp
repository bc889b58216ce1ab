#pragma once
// Striking off the top of a specimen (issue 14): the few spheres that stand proud of the surface
// after the last layer has settled are moved into its hollows, as a laboratory levels the top of its
// last layer by hand before the cover plate goes on.

#include <vector>

namespace ugm {

// Every sphere whose top stands more than `threshold_m` above the median surface (the highest top
// in each 25 x 25 mm column holding a sphere centre, as `describe_packing` measures the top's
// protrusion) is lifted out, highest first, and dropped at the centre of the column whose top is
// lowest (pulled into the mould where that centre is too near the wall), at the lowest height where
// it clears every sphere by `gap_m`; the column tops are updated after each drop. Returns how many
// were moved. A function of the positions alone: no random draw.
int strike_off(std::vector<double>& x_m, std::vector<double>& y_m, std::vector<double>& z_m, const std::vector<double>& diameters_m,
               double mould_radius_m, double threshold_m, double gap_m);

}  // namespace ugm
