// The fit's linearised uncertainty against closed forms: one parameter's standard error is
// sqrt(scale / |J|^2); the floor with unlimited seeds divides it by sqrt(1 + n/K) when every
// residual rests on n repetitions; a column of zeros or a direction the bounds cannot pin is not
// identifiable; two parameters that move the residuals alike trade off.

#include <catch2/catch.hpp>

#include <cmath>

#include "calib/fit_uncertainty.hpp"

namespace {

ugm::FittedParameter parameter(const std::string& name, double value, double lower, double upper) {
  return {name, value, {lower, upper}, 0.1 * value};
}

}  // namespace

TEST_CASE("fit uncertainty: one parameter's standard error, interval and floor in closed form", "[fit][uncertainty]") {
  Eigen::MatrixXd J(3, 1);
  J << 1.0, 2.0, 2.0;  // |J|^2 = 9
  const std::vector<std::size_t> three_repetitions(3, 3);
  const auto u = ugm::linearised_uncertainty(J, three_repetitions, 6, 4.0, 2.0, {parameter("E_GPa", 45.0, 5.0, 150.0)});
  REQUIRE(u.parameters.size() == 1);
  const ugm::ParameterInterval& E = u.parameters[0];
  REQUIRE(E.identifiable);
  CHECK(E.stderr_ == Approx(std::sqrt(4.0 / 9.0)));
  CHECK(E.ci95_lower == Approx(45.0 - 2.0 * E.stderr_));
  CHECK(E.ci95_upper == Approx(45.0 + 2.0 * E.stderr_));
  CHECK(E.stderr_unlimited_seeds == Approx(E.stderr_ / std::sqrt(1.0 + 3.0 / 6.0)));
  CHECK(u.warnings.empty());
  // Residuals on different repetition counts weigh in by their own factor: rows 1 and 2 grow by
  // sqrt(1 + 3/6), row 3 (n = 1) by sqrt(1 + 1/6).
  const auto mixed = ugm::linearised_uncertainty(J, {3, 3, 1}, 6, 4.0, 2.0, {parameter("E_GPa", 45.0, 5.0, 150.0)});
  CHECK(mixed.parameters[0].stderr_unlimited_seeds == Approx(std::sqrt(4.0 / (1.5 * 1.0 + 1.5 * 4.0 + (7.0 / 6.0) * 4.0))));
}

TEST_CASE("fit uncertainty: an interval is clipped to the bounds, and one wider than them is no measurement", "[fit][uncertainty]") {
  Eigen::MatrixXd J(2, 1);
  J << 0.1, 0.0;  // se = 10 at scale 1
  const auto near_bound = ugm::linearised_uncertainty(J, {3, 3}, 8, 1.0, 2.0, {parameter("cw", 0.3, 0.0, 50.0)});
  REQUIRE(near_bound.parameters[0].identifiable);  // 2 * 2 * 10 = 40 < 50
  CHECK(near_bound.parameters[0].ci95_lower == 0.0);
  CHECK(near_bound.parameters[0].ci95_upper == Approx(20.3));
  const auto wide = ugm::linearised_uncertainty(J, {3, 3}, 8, 1.0, 2.0, {parameter("cw", 0.3, 0.02, 1.0)});
  CHECK_FALSE(wide.parameters[0].identifiable);
  REQUIRE(wide.warnings.size() == 1);
  CHECK(wide.warnings[0].find("cw is not identifiable") == 0);
  CHECK(wide.warnings[0].find("not told apart") != std::string::npos);
  CHECK(wide.correlation[0][0].is_null());
}

TEST_CASE("fit uncertainty: a parameter no residual sees, and two that the residuals see alike", "[fit][uncertainty]") {
  Eigen::MatrixXd J(3, 2);
  J << 1.0, 0.0, 2.0, 0.0, 1.0, 0.0;
  const auto blind = ugm::linearised_uncertainty(J, {3, 3, 3}, 8, 1.0, 2.0,
                                                 {parameter("E_GPa", 45.0, 5.0, 150.0), parameter("sigma_w_MPa", 300.0, 50.0, 1000.0)});
  CHECK(blind.parameters[0].identifiable);
  CHECK_FALSE(blind.parameters[1].identifiable);
  REQUIRE(blind.warnings.size() == 1);
  CHECK(blind.warnings[0].find("changes no residual at all") != std::string::npos);

  Eigen::MatrixXd alike(3, 2);
  alike << 1.0, 1.05, 2.0, 1.95, 1.0, 1.0;
  const auto traded = ugm::linearised_uncertainty(alike, {3, 3, 3}, 8, 1.0, 2.0,
                                                  {parameter("E_GPa", 45.0, -1e6, 1e6), parameter("cw", 0.3, -1e6, 1e6)});
  REQUIRE(traded.parameters[0].identifiable);
  REQUIRE(traded.parameters[1].identifiable);
  const double c = traded.correlation[1][0].get<double>();
  CHECK(c < -0.9);
  CHECK(traded.correlation[0][1].get<double>() == Approx(c));
  bool warned = false;
  for (const auto& w : traded.warnings) warned = warned || w.find("cw and E_GPa trade off") == 0;
  CHECK(warned);
}
