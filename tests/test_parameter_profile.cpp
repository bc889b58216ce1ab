// The profile of a diagnosis candidate (calib/parameter_profile.hpp): its grid and its likelihood
// ratio interval against closed forms, a chi2 that is a parabola in the parameter.

#include <catch2/catch.hpp>

#include <cmath>

#include "calib/parameter_profile.hpp"

TEST_CASE("profile grid: every count from the base up, a continuous range in 6 steps and the base value", "[diagnosis][profile]") {
  CHECK(ugm::profile_grid(1.0, 1.0, 5.0, true) == std::vector<double>{1, 2, 3, 4, 5});
  CHECK(ugm::profile_grid(3.0, 1.0, 5.0, true) == std::vector<double>{3, 4, 5});
  const std::vector<double> wall = ugm::profile_grid(0.7, 0.0, 1.2, false);
  REQUIRE(wall.size() == 8);
  CHECK(wall.front() == 0.0);
  CHECK(wall[4] == Approx(0.7));
  CHECK(wall.back() == Approx(1.2));
  CHECK(std::is_sorted(wall.begin(), wall.end()));
  CHECK(ugm::profile_grid(0.6, 0.0, 1.2, false).size() == 7);  // the base on the grid: not twice
  CHECK_THROWS_AS(ugm::profile_grid(1.5, 0.0, 1.2, false), std::invalid_argument);
}

TEST_CASE("profile interval of a parabola: its ends interpolated between grid values, the range's end where chi2 never crosses", "[diagnosis][profile]") {
  const std::vector<double> values = ugm::profile_grid(0.7, 0.0, 1.2, false);
  const auto parabola = [&](double centre, double curvature) {
    std::vector<double> chi2;
    for (double v : values) chi2.push_back(10.0 + curvature * (v - centre) * (v - centre));
    return chi2;
  };
  // 100 (v - 0.2)^2: the exact interval 0.2 -+ 0.196; linear between 0 (4) and 0.2 (0) the low
  // end is 0.2 - 0.2 * 3.84 / 4, and between 0.2 and 0.4 (4) the high end 0.2 + 0.2 * 3.84 / 4.
  const double share = ugm::profile_chi2_95 / 4.0;
  const ugm::ProfileInterval narrow = ugm::profile_interval(values, parabola(0.2, 100.0), false);
  CHECK(values[narrow.best] == Approx(0.2));
  CHECK(narrow.low == Approx(0.2 - share * 0.2));
  CHECK(narrow.high == Approx(0.2 + share * 0.2));
  // 4 (v - 0.05)^2 has its best at the range's end and rises 3.84 above it only past 1.0.
  const ugm::ProfileInterval flat = ugm::profile_interval(values, parabola(0.05, 4.0), false);
  CHECK(flat.best == 0);
  CHECK(flat.low == 0.0);
  CHECK(flat.high > 1.0);
  CHECK(flat.high < 1.2);
  // A value whose runs failed cannot be ruled out: the interval holds it (the crossing from 0.2 to
  // 0.6, 0.296, would not).
  std::vector<double> with_gap = parabola(0.2, 100.0);
  with_gap[2] = NAN;  // 0.4
  const ugm::ProfileInterval gap = ugm::profile_interval(values, with_gap, false);
  CHECK(gap.high == Approx(0.4));
  CHECK(gap.low == Approx(narrow.low));
  // A count: every count within the threshold, nothing interpolated.
  const ugm::ProfileInterval counts = ugm::profile_interval({1, 2, 3, 4, 5}, {21.3, 5.62, 5.62, 5.0, 9.5}, true);
  CHECK(counts.best == 3);
  CHECK(counts.low == 2);
  CHECK(counts.high == 4);
  CHECK_THROWS_AS(ugm::profile_interval({1, 2}, {NAN, NAN}, true), std::runtime_error);
}
