// MODEL.md §9: sieving, the base fragment model, and the breakage index Bg (eq. 19).

#include <catch2/catch.hpp>

#include <vector>

#include "core/fragment_model.hpp"
#include "core/sieve_analysis.hpp"

using ugm::SieveSet;

TEST_CASE("spheres are retained on the largest sieve not exceeding their diameter", "[sieve]") {
  const SieveSet sieves = SieveSet::paper_default();
  REQUIRE(sieves.class_count() == 12);
  CHECK(sieves.size_class(0.01e-3) == 0);   // pan
  CHECK(sieves.size_class(13e-3) == 9);     // on 11.2 mm
  CHECK(sieves.size_class(8e-3) == 8);      // on 8 mm exactly
  CHECK(sieves.size_class(7.99e-3) == 7);   // on 4 mm
  CHECK(sieves.size_class(30e-3) == 11);    // on 22.4 mm
  CHECK_THROWS_WITH(SieveSet({4e-3, 2e-3}), Catch::Contains("increase"));
}

TEST_CASE("Bg of the DATA.md example sieve change equals the hand-computed value", "[bg]") {
  // Masses retained (g) on 0.063 ... 22.4 mm, before and after; no pan. The 11.2 mm sieve lost
  // 51.3 g to the finer sieves: Bg = 51.3 / 1450 * 100 = 3.537931 %.
  const std::vector<double> before_g = {0, 0, 0, 0, 0, 0, 0, 0, 1450.0, 0, 0};
  const std::vector<double> after_g = {0.4, 0.3, 0.5, 0.8, 1.0, 2.1, 6.0, 40.2, 1398.7, 0, 0};
  const auto percent = [](const std::vector<double>& masses) {
    std::vector<double> with_pan = {0.0};
    with_pan.insert(with_pan.end(), masses.begin(), masses.end());
    return ugm::SieveAnalysis{with_pan}.retained_percent();
  };
  CHECK(ugm::breakage_index_percent(percent(before_g), percent(after_g)) == Approx(3.537931).epsilon(1e-6));
  CHECK_THROWS_WITH(ugm::breakage_index_percent({1, 2}, {1, 2, 3}), Catch::Contains("2 classes"));
}

TEST_CASE("the base fragment model moves a fractured particle to the next smaller sieve", "[bg][fragments]") {
  const SieveSet sieves = SieveSet::paper_default();
  const ugm::NextSmallerSieveFragments fragments;
  SECTION("two of ten 13 mm spheres fracture: 20 % moves from 11.2 to 8 mm, Bg = 20") {
    const std::vector<double> d(10, 13e-3);
    std::vector<bool> fractured(10, false);
    fractured[3] = fractured[7] = true;
    const auto before = ugm::sieve_spheres(sieves, d).retained_percent();
    const auto after = ugm::sieve_after_fracture(sieves, d, fractured, fragments).retained_percent();
    CHECK(after[8] == Approx(20.0));
    CHECK(after[9] == Approx(80.0));
    CHECK(ugm::breakage_index_percent(before, after) == Approx(20.0));
  }
  SECTION("mixed sizes: a 9 mm and a 1.5 mm sphere break; Bg by hand") {
    // Volumes ~ d^3: 9^3 = 729, 1.5^3 = 3.375, 14^3 = 2744; total 3476.375.
    // Fractured 9 mm (on 8) -> 4-8 class; 1.5 mm (on 1) -> 0.5-1 class.
    const std::vector<double> d = {9e-3, 1.5e-3, 14e-3};
    const std::vector<bool> fractured = {true, true, false};
    const auto before = ugm::sieve_spheres(sieves, d).retained_percent();
    const auto after = ugm::sieve_after_fracture(sieves, d, fractured, fragments).retained_percent();
    CHECK(ugm::breakage_index_percent(before, after) == Approx(100.0 * (729.0 + 3.375) / 3476.375));
  }
  SECTION("what passes the finest sieve stays in the pan") {
    const std::vector<double> d = {0.05e-3, 13e-3};
    const auto after = ugm::sieve_after_fracture(sieves, d, std::vector<bool>{true, false}, fragments);
    CHECK(after.class_volume_m3[0] > 0.0);
    CHECK(after.total() == Approx(ugm::sieve_spheres(sieves, d).total()));
  }
  CHECK_THROWS_WITH(ugm::sieve_after_fracture(sieves, {1e-3}, std::vector<bool>{true, false}, fragments),
                    Catch::Contains("1 diameters but 2"));
}
