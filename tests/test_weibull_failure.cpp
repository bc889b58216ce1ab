// MODEL.md §5: the quantile-to-failure-stress map reproduces the Weibull law (eq. 16), and the
// critical force (eq. 15) scales with R0 as the weakest-link model says.

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "core/seeded_random.hpp"
#include "core/weibull_failure.hpp"
#include "ks_test.hpp"

using ugm::WeibullFailure;

TEST_CASE("100 000 quantiles give failure stresses that pass a KS test against eq. 16", "[weibull]") {
  const WeibullFailure failure({300e6, 3.87});
  constexpr std::size_t n = 100000;
  for (double r0 : {3.25e-3, 0.9e-3}) {
    ugm::SeededRandom random(20261214);
    std::vector<double> stresses(n);
    for (double& s : stresses) s = failure.failure_stress_Pa(random.uniform_open(), r0);
    const double d = ugm_test::ks_statistic(stresses, [&](double s) { return failure.failure_probability(s, r0); });
    INFO("R0 " << r0 << " KS D = " << d);
    CHECK(d < ugm_test::ks_critical_1_percent(n));

    // The test has teeth: the same sample against a law 5 % off in m, or 3 % off in sigma_w, fails.
    const WeibullFailure wrong_m({300e6, 3.87 * 1.05}), wrong_sigma({309e6, 3.87});
    CHECK(ugm_test::ks_statistic(stresses, [&](double s) { return wrong_m.failure_probability(s, r0); }) >
          ugm_test::ks_critical_1_percent(n));
    CHECK(ugm_test::ks_statistic(stresses, [&](double s) { return wrong_sigma.failure_probability(s, r0); }) >
          ugm_test::ks_critical_1_percent(n));
  }
}

TEST_CASE("the median critical force scales as R0^(2 - 3/m)", "[weibull]") {
  for (double m : {2.0, 3.87, 8.0}) {
    const WeibullFailure failure({300e6, m});
    // Least-squares slope of log F_C,median against log R0 over a decade of radii.
    std::vector<double> x, y;
    for (double r0 = 0.5e-3; r0 <= 8e-3; r0 *= 1.25) {
      x.push_back(std::log(r0));
      y.push_back(std::log(failure.critical_force_N(0.5, r0)));
    }
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < x.size(); ++i) mx += x[i] / x.size(), my += y[i] / x.size();
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
    CHECK(sxy / sxx == Approx(2.0 - 3.0 / m).epsilon(1e-9));
  }
}

TEST_CASE("the paper's median failure stress at the reference radius is sigma_w (ln 2)^(1/m)", "[weibull]") {
  const WeibullFailure failure({300e6, 3.87});
  CHECK(failure.failure_stress_Pa(0.5, 6.25e-3) == Approx(300e6 * std::pow(std::log(2.0), 1.0 / 3.87)));
  CHECK(failure.failure_probability(failure.failure_stress_Pa(0.3, 2e-3), 2e-3) == Approx(0.3).epsilon(1e-12));
}

TEST_CASE("critical force factorises into a particle factor and a contact factor", "[weibull]") {
  const WeibullFailure failure({300e6, 3.87});
  for (double u : {0.01, 0.5, 0.99})
    for (double r0 : {1e-3, 3.25e-3, 6.5e-3})
      CHECK(failure.strength_factor(u) * failure.radius_factor(r0) ==
            Approx(failure.critical_force_N(u, r0)).epsilon(1e-12));
}

TEST_CASE("bad Weibull input is refused with the value", "[weibull]") {
  CHECK_THROWS_WITH(WeibullFailure({-1.0, 3.87}), Catch::Contains("sigma_w") && Catch::Contains("-1"));
  CHECK_THROWS_WITH(WeibullFailure({300e6, 0.0}), Catch::Contains("m must be positive"));
  const WeibullFailure failure({300e6, 3.87});
  CHECK_THROWS_WITH(failure.critical_force_N(1.0, 1e-3), Catch::Contains("quantile"));
}
