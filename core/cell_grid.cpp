#include "core/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ugm {

std::vector<CandidatePair> find_candidate_pairs(const Particles& p, double skin_m) {
  const std::size_t n = p.size();
  std::vector<CandidatePair> pairs;
  if (n < 2) return pairs;
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  const std::vector<double>* coord[3] = {&p.x, &p.y, &p.z};
  double max_radius = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], (*coord[a])[i]), hi[a] = std::max(hi[a], (*coord[a])[i]);
    max_radius = std::max(max_radius, p.radius[i]);
  }
  // One cell spans the longest possible interaction, so only the 26 neighbours need a look.
  const double cell = 2.0 * max_radius + skin_m;
  long dims[3];
  for (int a = 0; a < 3; ++a) dims[a] = std::max(1L, static_cast<long>((hi[a] - lo[a]) / cell) + 1);
  const std::size_t cell_count = static_cast<std::size_t>(dims[0] * dims[1] * dims[2]);

  // Counting sort of particles into cells (CSR), in index order within each cell.
  std::vector<std::uint32_t> cell_of(n);
  std::vector<std::uint32_t> start(cell_count + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    long c[3];
    for (int a = 0; a < 3; ++a) c[a] = std::min(dims[a] - 1, static_cast<long>(((*coord[a])[i] - lo[a]) / cell));
    cell_of[i] = static_cast<std::uint32_t>((c[2] * dims[1] + c[1]) * dims[0] + c[0]);
    ++start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < cell_count; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> members(n);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) members[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);

  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t first_of_i = pairs.size();
    const long ci = cell_of[i];
    const long cx = ci % dims[0], cy = (ci / dims[0]) % dims[1], cz = ci / (dims[0] * dims[1]);
    for (long dz = -1; dz <= 1; ++dz) {
      const long z = cz + dz;
      if (z < 0 || z >= dims[2]) continue;
      for (long dy = -1; dy <= 1; ++dy) {
        const long y = cy + dy;
        if (y < 0 || y >= dims[1]) continue;
        for (long dx = -1; dx <= 1; ++dx) {
          const long x = cx + dx;
          if (x < 0 || x >= dims[0]) continue;
          const std::size_t c = static_cast<std::size_t>((z * dims[1] + y) * dims[0] + x);
          for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) {
            const std::uint32_t j = members[k];
            if (j <= i) continue;
            const double reach = p.radius[i] + p.radius[j] + skin_m;
            const double ddx = p.x[i] - p.x[j], ddy = p.y[i] - p.y[j], ddz = p.z[i] - p.z[j];
            if (ddx * ddx + ddy * ddy + ddz * ddz < reach * reach)
              pairs.push_back({static_cast<std::uint32_t>(i), j});
          }
        }
      }
    }
    // Pairs come out grouped by i already; ordering each group by j completes the (i, j) order.
    std::sort(pairs.begin() + static_cast<long>(first_of_i), pairs.end(),
              [](const CandidatePair& a, const CandidatePair& b) { return a.j < b.j; });
  }
  return pairs;
}

}  // namespace ugm
