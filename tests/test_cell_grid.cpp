// The cell grid finds exactly the pairs a brute-force search finds, in (i, j) order.

#include <catch2/catch.hpp>

#include "core/cell_grid.hpp"
#include "core/seeded_random.hpp"

TEST_CASE("candidate pairs match a brute-force search, sorted by (i, j)", "[cell_grid]") {
  ugm::SeededRandom random(11);
  ugm::Particles p;
  for (int k = 0; k < 1500; ++k) {
    const double r = 1e-3 + 7e-3 * random.uniform_open();  // 2-16 mm, like the dense specimen
    p.add(0.1 * random.uniform_open(), 0.1 * random.uniform_open(), 0.15 * random.uniform_open(), r, 1.0, 45e9);
  }
  const double skin = 0.5e-3;
  const auto pairs = ugm::find_candidate_pairs(p, skin);
  std::vector<ugm::CandidatePair> brute;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const double reach = p.radius[i] + p.radius[j] + skin;
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
      if (dx * dx + dy * dy + dz * dz < reach * reach) brute.push_back({i, j});
    }
  REQUIRE(brute.size() > 1000);
  REQUIRE(pairs.size() == brute.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    CHECK(pairs[k].i == brute[k].i);
    CHECK(pairs[k].j == brute[k].j);
  }
}
