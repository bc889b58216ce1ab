#include "core/strike_off.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "core/packing_descriptors.hpp"

namespace ugm {

int strike_off(std::vector<double>& x, std::vector<double>& y, std::vector<double>& z, const std::vector<double>& diameters,
               double mould_radius, double threshold, double gap) {
  const std::size_t n = diameters.size();
  std::vector<double> radius(n);
  for (std::size_t i = 0; i < n; ++i) radius[i] = diameters[i] / 2.0;  // as the particles hold them
  std::map<SurfaceColumn, double> column_top = column_tops(x, y, z, radius);
  const double median = median_surface(column_top);
  std::vector<std::size_t> proud;
  for (std::size_t i = 0; i < n; ++i)
    if (z[i] + radius[i] > median + threshold) proud.push_back(i);
  std::sort(proud.begin(), proud.end(), [&](std::size_t a, std::size_t b) {
    return z[a] + radius[a] > z[b] + radius[b] || (z[a] + radius[a] == z[b] + radius[b] && a < b);
  });
  for (std::size_t i : proud) {
    const double r = radius[i];
    // the lowest column; its centre pulled into the mould for a sphere of this size
    double best_top = INFINITY, best_x = 0.0, best_y = 0.0;
    for (const auto& [column, top] : column_top) {
      double cx = (column.first + 0.5) * surface_column_width_m, cy = (column.second + 0.5) * surface_column_width_m;
      const double reach = mould_radius - r - gap, off = std::hypot(cx, cy);
      if (off > reach) cx *= reach / off, cy *= reach / off;
      if (top < best_top) best_top = top, best_x = cx, best_y = cy;
    }
    // dropped onto the spheres under it: the lowest height at which it clears them all
    double drop_z = r + gap;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double reach = r + radius[j] + gap;
      const double horizontal2 = (x[j] - best_x) * (x[j] - best_x) + (y[j] - best_y) * (y[j] - best_y);
      if (horizontal2 < reach * reach) drop_z = std::max(drop_z, z[j] + std::sqrt(reach * reach - horizontal2));
    }
    x[i] = best_x, y[i] = best_y, z[i] = drop_z;
    column_top = column_tops(x, y, z, radius);
  }
  return static_cast<int>(proud.size());
}

}  // namespace ugm
