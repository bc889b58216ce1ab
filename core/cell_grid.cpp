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
  double min_radius = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], (*coord[a])[i]), hi[a] = std::max(hi[a], (*coord[a])[i]);
    min_radius = std::min(min_radius, p.radius[i]);
  }
  // Each pair is looked for from its larger particle only (the lower index between equals), which
  // need look no further than its own diameter plus the skin, since r_i + r_j <= 2 max(r_i, r_j).
  // So the cells are sized by the smallest particles, the many of a graded specimen, and they look
  // at their 26 neighbours only; a 16 mm sphere looks further. A cell holds about one particle at
  // least, however small the smallest (fragments).
  const double volume = std::max(hi[0] - lo[0], 1e-9) * std::max(hi[1] - lo[1], 1e-9) * std::max(hi[2] - lo[2], 1e-9);
  const double cell = std::max(2.0 * min_radius + skin_m, std::cbrt(volume / double(n)));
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
    const double ri = p.radius[i];
    const long ci = cell_of[i];
    const long cx = ci % dims[0], cy = (ci / dims[0]) % dims[1], cz = ci / (dims[0] * dims[1]);
    // |floor(a / c) - floor(b / c)| <= ceil(|a - b| / c): the cells a partner within 2 r_i + skin can be in
    const long reach_cells = static_cast<long>(std::ceil((2.0 * ri + skin_m) / cell));
    for (long z = std::max(0L, cz - reach_cells); z <= std::min(dims[2] - 1, cz + reach_cells); ++z)
      for (long y = std::max(0L, cy - reach_cells); y <= std::min(dims[1] - 1, cy + reach_cells); ++y)
        for (long x = std::max(0L, cx - reach_cells); x <= std::min(dims[0] - 1, cx + reach_cells); ++x) {
          const std::size_t c = static_cast<std::size_t>((z * dims[1] + y) * dims[0] + x);
          for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) {
            const std::uint32_t j = members[k];
            const double rj = p.radius[j];
            if (rj > ri || (rj == ri && j <= i)) continue;  // the other one looks for this pair
            // As (a, b) with a < b, the same arithmetic whichever found it: the pair set is the one
            // an all-pairs search finds, bit for bit.
            const std::uint32_t a = std::min(static_cast<std::uint32_t>(i), j), b = std::max(static_cast<std::uint32_t>(i), j);
            const double reach = p.radius[a] + p.radius[b] + skin_m;
            const double ddx = p.x[a] - p.x[b], ddy = p.y[a] - p.y[b], ddz = p.z[a] - p.z[b];
            if (ddx * ddx + ddy * ddy + ddz * ddz < reach * reach) pairs.push_back({a, b});
          }
        }
  }
  std::sort(pairs.begin(), pairs.end(), [](const CandidatePair& u, const CandidatePair& v) { return u.i < v.i || (u.i == v.i && u.j < v.j); });
  return pairs;
}

}  // namespace ugm
