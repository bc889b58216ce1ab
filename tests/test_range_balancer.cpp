// The shares of the step's loops (core/range_balancer.hpp) and the spatial order they rely on
// (core/spatial_order.hpp), with made-up times: shares that cover the range, that move work from
// a slow share to a fast one until both take as long, that stay put when they already do, and an
// order that keeps neighbours together and is undone exactly.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/range_balancer.hpp"
#include "core/spatial_order.hpp"

TEST_CASE("range shares cover the range once, in order, for any thread count", "[range_balancer]") {
  ugm::RangeBalancer shares;
  shares.prepare(3);
  for (int threads = 1; threads <= 3; ++threads) {
    long next = 0;
    for (int t = 0; t < threads; ++t) {
      const auto [first, last] = shares.share(t, threads, 1001);
      CHECK(first == next);
      CHECK(last >= first);
      next = last;
    }
    CHECK(next == 1001);
  }
}

TEST_CASE("range shares move work from the slower thread until both take as long", "[range_balancer]") {
  // The first 30 % of the range costs 4 an iteration, the rest 1 (1.9 in all): the two threads
  // take 0.95 each when the first has the first 0.95 / 4 = 23.75 %.
  const auto cost = [](double a, double b) {
    const auto upto = [](double x) { return 4.0 * std::min(x, 0.3) + std::max(x - 0.3, 0.0); };
    return upto(b) - upto(a);
  };
  ugm::RangeBalancer shares;
  shares.prepare(2);
  for (int step = 0; step < 40; ++step) {
    const double b = shares.boundaries(2)[1];
    shares.took({cost(0.0, b), cost(b, 1.0)}, 100000);
  }
  const double b = shares.boundaries(2)[1];
  CHECK(b == Approx(0.2375).margin(1e-3));
  CHECK(cost(0.0, b) == Approx(cost(b, 1.0)).epsilon(1e-2));
}

TEST_CASE("range shares that already take as long stay put, and a thread keeps a share to be timed on", "[range_balancer]") {
  ugm::RangeBalancer shares;
  shares.prepare(2);
  shares.took({0.5, 0.5}, 1000);
  CHECK(shares.boundaries(2)[1] == Approx(0.5));
  for (int step = 0; step < 100; ++step) shares.took({1.0, 0.0}, 1000);  // the second share costs nothing
  CHECK(shares.boundaries(2)[1] >= 0.02 - 1e-12);
  CHECK(shares.boundaries(2)[1] < 0.05);
  shares.took({0.0, 0.0}, 1000);  // nothing measured: nothing moves
  const double before = shares.boundaries(2)[1];
  shares.took({std::nan(""), 1.0}, 1000);
  CHECK(shares.boundaries(2)[1] == before);
}

TEST_CASE("the spatial order keeps neighbours together and is undone exactly", "[range_balancer]") {
  ugm::Particles p;
  // Two clusters far apart, their members interleaved in the given order.
  for (int k = 0; k < 200; ++k) {
    const double side = k % 2 ? 0.04 : -0.04;
    p.add(side + 1e-4 * (k % 7), 1e-4 * (k % 5), 0.01 + 1e-4 * (k % 3), 0.001, 1e-3, 45e9);
  }
  const std::vector<std::uint32_t> order = ugm::spatial_order(p);
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::uint32_t> all(p.size());
  std::iota(all.begin(), all.end(), 0u);
  CHECK(sorted == all);  // a permutation
  int changes = 0;       // of cluster along the order: once, where the interleaved order has 199
  for (std::size_t k = 1; k < order.size(); ++k) changes += (p.x[order[k]] > 0) != (p.x[order[k - 1]] > 0);
  CHECK(changes == 1);
  const ugm::Particles engine = ugm::gathered(p, order);
  ugm::Particles back;
  ugm::scatter_into(engine, order, back);
  CHECK(back.x == p.x);
  CHECK(back.y == p.y);
  CHECK(back.z == p.z);
  CHECK(back.radius == p.radius);
  CHECK(ugm::spatial_order(p) == order);  // the same positions, the same order
}
