#include "core/spatial_order.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace ugm {

namespace {
// The 10 bits of v spread to every third bit.
std::uint64_t spread_bits(std::uint32_t v) {
  std::uint64_t r = 0;
  for (int b = 0; b < 10; ++b) r |= static_cast<std::uint64_t>((v >> b) & 1u) << (3 * b);
  return r;
}

template <typename T>
std::vector<T> gather(const std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  return out;
}

template <typename T>
void scatter(const std::vector<T>& from, const std::vector<std::uint32_t>& order, std::vector<T>& to) {
  to.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) to[order[k]] = from[k];
}
}  // namespace

std::vector<std::uint32_t> spatial_order(const Particles& p) {
  const std::size_t n = p.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n < 2) return order;
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  double max_radius = 0.0;
  const std::vector<double>* coord[3] = {&p.x, &p.y, &p.z};
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], (*coord[a])[i]), hi[a] = std::max(hi[a], (*coord[a])[i]);
    max_radius = std::max(max_radius, p.radius[i]);
  }
  // Cells of a largest diameter, or coarser where 1024 a side would not span the specimen.
  double cell = 2.0 * max_radius;
  for (int a = 0; a < 3; ++a) cell = std::max(cell, (hi[a] - lo[a]) / 1023.0);
  if (!(cell > 0.0)) return order;
  std::vector<std::uint64_t> code(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t c = 0;
    for (int a = 0; a < 3; ++a) {
      const double at = ((*coord[a])[i] - lo[a]) / cell;
      const std::uint32_t bin = at > 0.0 ? static_cast<std::uint32_t>(std::min(at, 1023.0)) : 0u;
      c |= spread_bits(bin) << a;
    }
    code[i] = c;
  }
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return code[a] < code[b]; });
  return order;
}

Particles gathered(const Particles& p, const std::vector<std::uint32_t>& order) {
  Particles out;
  out.x = gather(p.x, order), out.y = gather(p.y, order), out.z = gather(p.z, order);
  out.vx = gather(p.vx, order), out.vy = gather(p.vy, order), out.vz = gather(p.vz, order);
  out.fx = gather(p.fx, order), out.fy = gather(p.fy, order), out.fz = gather(p.fz, order);
  out.radius = gather(p.radius, order);
  out.mass = gather(p.mass, order);
  out.youngs_modulus = gather(p.youngs_modulus, order);
  out.initial_modulus = gather(p.initial_modulus, order);
  out.strength_factor = gather(p.strength_factor, order);
  out.fractured = gather(p.fractured, order);
  out.may_fracture = gather(p.may_fracture, order);
  out.fracture_count = gather(p.fracture_count, order);
  return out;
}

void scatter_into(const Particles& from, const std::vector<std::uint32_t>& order, Particles& to) {
  scatter(from.x, order, to.x), scatter(from.y, order, to.y), scatter(from.z, order, to.z);
  scatter(from.vx, order, to.vx), scatter(from.vy, order, to.vy), scatter(from.vz, order, to.vz);
  scatter(from.fx, order, to.fx), scatter(from.fy, order, to.fy), scatter(from.fz, order, to.fz);
  scatter(from.radius, order, to.radius);
  scatter(from.mass, order, to.mass);
  scatter(from.youngs_modulus, order, to.youngs_modulus);
  scatter(from.initial_modulus, order, to.initial_modulus);
  scatter(from.strength_factor, order, to.strength_factor);
  scatter(from.fractured, order, to.fractured);
  scatter(from.may_fracture, order, to.may_fracture);
  scatter(from.fracture_count, order, to.fracture_count);
}

}  // namespace ugm
