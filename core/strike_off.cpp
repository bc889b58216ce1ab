#include "core/strike_off.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "core/packing_descriptors.hpp"

namespace ugm {

namespace {

// A 25 x 25 mm column of the plan, by the sphere centres it holds.
using Column = std::pair<long, long>;

Column column_of(double x, double y) {
  return {static_cast<long>(std::floor(x / surface_column_width_m)), static_cast<long>(std::floor(y / surface_column_width_m))};
}

std::map<Column, double> column_tops(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z,
                                     const std::vector<double>& diameters) {
  std::map<Column, double> tops;
  for (std::size_t i = 0; i < diameters.size(); ++i) {
    auto [it, fresh] = tops.emplace(column_of(x[i], y[i]), z[i] + diameters[i] / 2.0);
    if (!fresh) it->second = std::max(it->second, z[i] + diameters[i] / 2.0);
  }
  return tops;
}

}  // namespace

int strike_off(std::vector<double>& x, std::vector<double>& y, std::vector<double>& z, const std::vector<double>& diameters,
               double mould_radius, double threshold, double gap) {
  const std::size_t n = diameters.size();
  std::map<Column, double> column_top = column_tops(x, y, z, diameters);
  std::vector<double> tops;
  for (const auto& [column, top] : column_top) tops.push_back(top);
  std::sort(tops.begin(), tops.end());
  const std::size_t m = tops.size();
  const double median = m % 2 ? tops[m / 2] : 0.5 * (tops[m / 2 - 1] + tops[m / 2]);
  std::vector<std::size_t> proud;
  for (std::size_t i = 0; i < n; ++i)
    if (z[i] + diameters[i] / 2.0 > median + threshold) proud.push_back(i);
  std::sort(proud.begin(), proud.end(), [&](std::size_t a, std::size_t b) {
    return z[a] + diameters[a] / 2.0 > z[b] + diameters[b] / 2.0 || (z[a] + diameters[a] / 2.0 == z[b] + diameters[b] / 2.0 && a < b);
  });
  for (std::size_t i : proud) {
    const double r = diameters[i] / 2.0;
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
      const double reach = r + diameters[j] / 2.0 + gap;
      const double horizontal2 = (x[j] - best_x) * (x[j] - best_x) + (y[j] - best_y) * (y[j] - best_y);
      if (horizontal2 < reach * reach) drop_z = std::max(drop_z, z[j] + std::sqrt(reach * reach - horizontal2));
    }
    x[i] = best_x, y[i] = best_y, z[i] = drop_z;
    column_top = column_tops(x, y, z, diameters);
  }
  return static_cast<int>(proud.size());
}

}  // namespace ugm
