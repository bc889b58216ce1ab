// The cell grid finds exactly the pairs a brute-force search finds, in (i, j) order.

#include <catch2/catch.hpp>

#include "core/cell_grid.hpp"
#include "core/seeded_random.hpp"

namespace {

// Every pair within r_i + r_j + skin, by looking at all of them, in (i, j) order.
std::vector<ugm::CandidatePair> brute_force(const ugm::Particles& p, double skin) {
  std::vector<ugm::CandidatePair> brute;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double reach = p.radius[i] + p.radius[j] + skin;
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
      if (dx * dx + dy * dy + dz * dz < reach * reach) brute.push_back({i, j});
    }
  return brute;
}

}  // namespace

TEST_CASE("candidate pairs match a brute-force search, sorted by (i, j)", "[cell_grid]") {
  ugm::SeededRandom random(11);
  ugm::Particles p;
  for (int k = 0; k < 1500; ++k) {
    const double r = 1e-3 + 7e-3 * random.uniform_open();  // 2-16 mm, like the dense specimen
    p.add(0.1 * random.uniform_open(), 0.1 * random.uniform_open(), 0.15 * random.uniform_open(), r, 1.0, 45e9);
  }
  const double skin = 0.5e-3;
  const auto pairs = ugm::find_candidate_pairs(p, skin);
  const auto brute = brute_force(p, skin);
  REQUIRE(brute.size() > 1000);
  REQUIRE(pairs.size() == brute.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    CHECK(pairs[k].i == brute[k].i);
    CHECK(pairs[k].j == brute[k].j);
  }
}

TEST_CASE("candidate pairs of equal spheres, of a few repeated sizes and of many small ones match brute force", "[cell_grid]") {
  // Ties in radius decide which particle looks for a pair; many small spheres beside a few large
  // ones size the cells by the small.
  ugm::SeededRandom random(5);
  const double sizes[] = {1e-3, 2e-3, 8e-3};
  for (int layout = 0; layout < 3; ++layout) {
    ugm::Particles p;
    for (int k = 0; k < 1200; ++k) {
      double r = 6.5e-3;                                   // equal spheres
      if (layout == 1) r = sizes[k % 3];                   // three sizes, each many times over
      if (layout == 2) r = k % 50 == 0 ? 8e-3 : 1e-3 + 0.2e-3 * random.uniform_open();  // a few large among many small
      p.add(0.1 * random.uniform_open(), 0.1 * random.uniform_open(), 0.12 * random.uniform_open(), r, 1.0, 45e9);
    }
    const double skin = layout == 2 ? 1.5e-3 : 0.5e-3;
    const auto pairs = ugm::find_candidate_pairs(p, skin);
    const auto brute = brute_force(p, skin);
    INFO("layout " << layout);
    REQUIRE(brute.size() > 150);
    REQUIRE(pairs.size() == brute.size());
    bool same = true;
    for (std::size_t k = 0; k < pairs.size(); ++k) same = same && pairs[k].i == brute[k].i && pairs[k].j == brute[k].j;
    CHECK(same);
  }
}
