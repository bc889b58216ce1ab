#include "core/packing_descriptors.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

namespace ugm {

SurfaceColumn surface_column_of(double x, double y) {
  return {static_cast<long>(std::floor(x / surface_column_width_m)), static_cast<long>(std::floor(y / surface_column_width_m))};
}

std::map<SurfaceColumn, double> column_tops(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z,
                                            const std::vector<double>& radius) {
  std::map<SurfaceColumn, double> tops;
  for (std::size_t i = 0; i < radius.size(); ++i) {
    auto [it, fresh] = tops.emplace(surface_column_of(x[i], y[i]), z[i] + radius[i]);
    if (!fresh) it->second = std::max(it->second, z[i] + radius[i]);
  }
  return tops;
}

double median_surface(const std::map<SurfaceColumn, double>& column_top) {
  std::vector<double> tops;
  for (const auto& [column, top] : column_top) tops.push_back(top);
  if (tops.empty()) return 0.0;
  std::sort(tops.begin(), tops.end());
  const std::size_t m = tops.size();
  return m % 2 ? tops[m / 2] : 0.5 * (tops[m / 2 - 1] + tops[m / 2]);
}

PackingDescriptors describe_packing(const Packing& p) {
  PackingDescriptors d;
  const std::size_t n = p.radius_m.size();
  if (n == 0) return d;
  double highest = 0.0;
  for (std::size_t i = 0; i < n; ++i) highest = std::max(highest, p.z_m[i] + p.radius_m[i]);
  d.median_surface_m = median_surface(column_tops(p.x_m, p.y_m, p.z_m, p.radius_m));
  d.top_protrusion_m = highest - d.median_surface_m;

  // Sweep in z: a pair can only touch within r_i + r_max.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.z_m[a] < p.z_m[b]; });
  const double r_max = *std::max_element(p.radius_m.begin(), p.radius_m.end());
  std::size_t contacts = 0;
  for (std::size_t a = 0; a < n; ++a) {
    const std::size_t i = order[a];
    for (std::size_t b = a + 1; b < n; ++b) {
      const std::size_t j = order[b];
      if (p.z_m[j] - p.z_m[i] > p.radius_m[i] + r_max) break;
      const double reach = p.radius_m[i] + p.radius_m[j];
      const double dx = p.x_m[i] - p.x_m[j], dy = p.y_m[i] - p.y_m[j], dz = p.z_m[i] - p.z_m[j];
      if (dx * dx + dy * dy + dz * dz < reach * reach) ++contacts;
    }
  }
  d.coordination_number = 2.0 * double(contacts) / double(n);
  return d;
}

}  // namespace ugm
