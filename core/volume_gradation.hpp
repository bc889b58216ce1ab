#pragma once
// A gradation as the cumulative volume fraction passing, G_V(d) (MODEL.md §7): either a sieve
// table, linear between sieves, or the Fuller / maximum density line over a truncated range.

#include <variant>
#include <vector>

namespace ugm {

class VolumeGradation {
 public:
  // Sieves strictly increasing; passing fractions in [0, 1], non-decreasing, 0 at the finest
  // sieve and 1 at the coarsest (sizes outside the table are unknown, and a DEM cannot draw them).
  static VolumeGradation sieve_table(std::vector<double> sieves_m, std::vector<double> passing_fraction);
  // eq. 18 renormalised over [d_min, d_max]: ((d/dmax)^n - (dmin/dmax)^n) / (1 - (dmin/dmax)^n).
  static VolumeGradation fuller(double min_diameter_m, double max_diameter_m, double exponent = 0.5);

  double passing_fraction(double diameter_m) const;  // G_V(d), 0 below d_min, 1 above d_max
  double min_diameter_m() const;                     // largest d with G_V(d) = 0
  double max_diameter_m() const;                     // smallest d with G_V(d) = 1
  // Where G_V has kinks (the sieves of a table, the range ends of a Fuller line): integration and
  // tabulation must put a node on each.
  std::vector<double> breakpoints_m() const;

 private:
  struct SieveTable {
    std::vector<double> sieves_m;
    std::vector<double> passing;
  };
  struct FullerLine {
    double min_diameter_m, max_diameter_m, exponent;
  };
  explicit VolumeGradation(std::variant<SieveTable, FullerLine> shape) : shape_(std::move(shape)) {}
  std::variant<SieveTable, FullerLine> shape_;
};

}  // namespace ugm
