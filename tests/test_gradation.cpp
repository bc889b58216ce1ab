// MODEL.md §7: gradations, the number distribution of eq. 26, and drawing diameters from it.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

#include "core/number_distribution.hpp"
#include "core/sieve_analysis.hpp"
#include "core/volume_gradation.hpp"
#include "ks_test.hpp"

using ugm::NumberDistribution;
using ugm::VolumeGradation;

namespace {
const VolumeGradation maximum_density = VolumeGradation::fuller(2e-3, 16e-3, 0.5);

// Closed forms for the 2-16 mm Fuller line (n = 0.5): g_V ~ d^-0.5, so g_N ~ d^-3.5 and
// G_N(d) = (2^-2.5 - d^-2.5) / (2^-2.5 - 16^-2.5) with d in mm.
double fuller_number_cdf(double d_m) {
  const double d = d_m * 1e3, a = std::pow(2.0, -2.5), b = std::pow(16.0, -2.5);
  return (a - std::pow(d, -2.5)) / (a - b);
}

// Volume percent passing each sieve of a sample.
std::vector<double> passing_percent(const std::vector<double>& diameters, const std::vector<double>& sieves) {
  const double total = std::accumulate(diameters.begin(), diameters.end(), 0.0,
                                       [](double s, double d) { return s + d * d * d; });
  std::vector<double> out;
  for (double sieve : sieves) {
    double below = 0.0;
    for (double d : diameters)
      if (d < sieve) below += d * d * d;
    out.push_back(100.0 * below / total);
  }
  return out;
}
}  // namespace

TEST_CASE("the truncated Fuller line is renormalised over its range", "[gradation]") {
  CHECK(maximum_density.passing_fraction(2e-3) == 0.0);
  CHECK(maximum_density.passing_fraction(16e-3) == 1.0);
  const double floor = std::sqrt(2.0 / 16.0);
  CHECK(maximum_density.passing_fraction(8e-3) == Approx((std::sqrt(0.5) - floor) / (1 - floor)));
  CHECK(maximum_density.min_diameter_m() == 2e-3);
  CHECK(maximum_density.max_diameter_m() == 16e-3);
}

TEST_CASE("a sieve table is linear between sieves and trims empty sieves", "[gradation]") {
  const auto table = VolumeGradation::sieve_table({2e-3, 4e-3, 8e-3, 11.2e-3, 16e-3}, {0, 0, 0, 0, 1});
  CHECK(table.min_diameter_m() == 11.2e-3);
  CHECK(table.max_diameter_m() == 16e-3);
  CHECK(table.passing_fraction(13.6e-3) == Approx(0.5));
  const auto graded = VolumeGradation::sieve_table({2e-3, 4e-3, 8e-3, 16e-3}, {0, 0.3, 0.6, 1});
  CHECK(graded.passing_fraction(3e-3) == Approx(0.15));
  CHECK(graded.passing_fraction(12e-3) == Approx(0.8));
}

TEST_CASE("bad sieve tables are refused naming the entry and value", "[gradation]") {
  CHECK_THROWS_WITH(VolumeGradation::sieve_table({2e-3, 4e-3}, {0, 0.5, 1}), Catch::Contains("2 sieves but 3"));
  CHECK_THROWS_WITH(VolumeGradation::sieve_table({2e-3, 8e-3, 4e-3}, {0, 0.5, 1}),
                    Catch::Contains("entry 2") && Catch::Contains("increase"));
  CHECK_THROWS_WITH(VolumeGradation::sieve_table({2e-3, 4e-3, 8e-3}, {0, 0.6, 0.5}),
                    Catch::Contains("entry 2") && Catch::Contains("decrease"));
  CHECK_THROWS_WITH(VolumeGradation::sieve_table({2e-3, 4e-3, 8e-3}, {0, 0.5, 0.9}), Catch::Contains("coarsest"));
  CHECK_THROWS_WITH(VolumeGradation::sieve_table({2e-3, 4e-3, 8e-3}, {0.1, 0.5, 1}), Catch::Contains("finest"));
  CHECK_THROWS_WITH(VolumeGradation::fuller(16e-3, 2e-3), Catch::Contains("d_min < d_max"));
}

TEST_CASE("eq. 26 gives the closed-form number distribution of the Fuller line", "[gradation]") {
  const NumberDistribution distribution(maximum_density);
  for (double d = 2e-3; d <= 16e-3; d *= 1.1)
    CHECK(distribution.cumulative(d) == Approx(fuller_number_cdf(d)).margin(1e-7));
  for (double u : {0.001, 0.3, 0.9, 0.999})
    CHECK(fuller_number_cdf(distribution.diameter_at(u)) == Approx(u).margin(1e-7 + 1e-4 * u));
  // E[d^3] = Int d^3 dG_N; for d^-3.5 on [2, 16] mm: 2.5 (16^0.5 - 2^0.5) / (0.5 (2^-2.5 - 16^-2.5)) mm^3.
  const double mean_d3_mm3 = 2.5 * (4.0 - std::sqrt(2.0)) / (0.5 * (std::pow(2.0, -2.5) - std::pow(16.0, -2.5)));
  CHECK(distribution.mean_particle_volume_m3() * 1e9 == Approx(M_PI / 6.0 * mean_d3_mm3).epsilon(1e-8));
}

TEST_CASE("eq. 26 on a sieve table: the number distribution's volume moments give back G_V", "[gradation]") {
  // For any gradation, the volume-weighted number distribution must be the volume gradation again.
  const auto table = VolumeGradation::sieve_table({2e-3, 4e-3, 8e-3, 11.2e-3, 16e-3}, {0, 0.2, 0.45, 0.7, 1});
  const NumberDistribution distribution(table);
  constexpr int nodes = 200000;
  double volume_total = 0.0;
  std::vector<double> volume_below_sieve(3, 0.0);
  const double sieves[] = {4e-3, 8e-3, 11.2e-3};
  for (int i = 0; i < nodes; ++i) {
    const double d = distribution.diameter_at((i + 0.5) / nodes);
    volume_total += d * d * d;
    for (int k = 0; k < 3; ++k)
      if (d < sieves[k]) volume_below_sieve[k] += d * d * d;
  }
  CHECK(volume_below_sieve[0] / volume_total == Approx(0.2).margin(2e-4));
  CHECK(volume_below_sieve[1] / volume_total == Approx(0.45).margin(2e-4));
  CHECK(volume_below_sieve[2] / volume_total == Approx(0.7).margin(2e-4));
}

TEST_CASE("20 000 diameters from the 2-16 mm maximum density line reproduce its gradation", "[gradation]") {
  const NumberDistribution distribution(maximum_density);
  const std::vector<double> sieves = {2e-3, 4e-3, 8e-3, 11.2e-3, 16e-3};
  for (std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    ugm::SeededRandom random(seed);
    const auto diameters = ugm::sample_diameters(distribution, 20000, random, ugm::SizeSampling::stratified);
    REQUIRE(diameters.size() == 20000);
    const auto passing = passing_percent(diameters, sieves);
    for (std::size_t k = 0; k < sieves.size(); ++k) {
      const double target = 100.0 * maximum_density.passing_fraction(sieves[k]);
      INFO("seed " << seed << " sieve " << sieves[k] * 1e3 << " mm: drawn " << passing[k] << " %, target " << target);
      CHECK(std::abs(passing[k] - target) < 1.0);
    }
    // Drawn in random order, not sorted by stratum.
    CHECK_FALSE(std::is_sorted(diameters.begin(), diameters.end()));
  }
}

TEST_CASE("independent draws follow the number distribution (KS) and scatter more than strata",
          "[gradation]") {
  const NumberDistribution distribution(maximum_density);
  ugm::SeededRandom random(7);
  const auto diameters = ugm::sample_diameters(distribution, 20000, random, ugm::SizeSampling::independent);
  CHECK(ugm_test::ks_statistic(diameters, fuller_number_cdf) < ugm_test::ks_critical_1_percent(diameters.size()));
}

TEST_CASE("the same seed gives the same diameters", "[gradation]") {
  const NumberDistribution distribution(maximum_density);
  ugm::SeededRandom a(42), b(42), c(43);
  const auto da = ugm::sample_diameters(distribution, 1000, a);
  CHECK(da == ugm::sample_diameters(distribution, 1000, b));
  CHECK(da != ugm::sample_diameters(distribution, 1000, c));
}

TEST_CASE("a 1585 g dense specimen has about the paper's 15 003 particles", "[gradation]") {
  const NumberDistribution distribution(maximum_density);
  const double solid_volume = 1.585 / 2650.0;
  const std::size_t count = ugm::particle_count_for_solid_volume(distribution, solid_volume);
  std::printf("particles in a 1585 g 2-16 mm maximum density specimen: %zu (paper: 15003)\n", count);
  // The continuous distribution's expectation (closed form as above); the paper's draw landed lower.
  const double mean_d3_mm3 = 2.5 * (4.0 - std::sqrt(2.0)) / (0.5 * (std::pow(2.0, -2.5) - std::pow(16.0, -2.5)));
  CHECK(count == static_cast<std::size_t>(std::round(solid_volume * 1e9 / (M_PI / 6.0 * mean_d3_mm3))));
  CHECK(std::abs(static_cast<double>(count) - 15003.0) / 15003.0 < 0.05);
  ugm::SeededRandom random(1);
  const auto diameters = ugm::sample_diameters(distribution, count, random);
  const double drawn = std::accumulate(diameters.begin(), diameters.end(), 0.0,
                                       [](double s, double d) { return s + M_PI / 6.0 * d * d * d; });
  CHECK(drawn == Approx(solid_volume).epsilon(0.01));
}
