// The fit's Gauss-Newton search (calib/least_squares_search.hpp) on residuals with known answers:
// a linear model's least squares are found (in a few steps: the search moves z, x = 1 / (1 + exp(-z))), an exponential decay is found within the budget, the
// points counted are the points paid for (the start and every Jacobian point), a step past a bound
// stops at the bound, and an error of the objective comes out as it went in.

#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <stdexcept>

#include "calib/least_squares_search.hpp"

namespace {

// A constant step in the unit coordinates, as the fit's 10 % of a value would be near 0.5.
double step_of(std::size_t, const std::vector<double>&) { return 0.02; }

}  // namespace

TEST_CASE("Gauss-Newton: a linear model's least squares, each point paid once", "[least squares]") {
  // r(x) = A x - b with A of full rank: the minimum is the normal equations' solution.
  Eigen::MatrixXd A(4, 2);
  A << 1, 0.2, 0.3, 1, 1, 1, 0.5, -0.4;
  Eigen::VectorXd x_true(2);
  x_true << 0.35, 0.6;
  Eigen::VectorXd b = A * x_true;
  b += Eigen::Vector4d(0.01, -0.02, 0.015, 0.005);  // not an exact fit: the answer is the least squares one
  const Eigen::VectorXd expected = A.colPivHouseholderQr().solve(b);
  std::set<std::vector<double>> seen;
  int calls = 0;
  auto residuals = [&](const std::vector<double>& x) {
    ++calls;
    seen.insert(x);
    return Eigen::VectorXd(A * Eigen::Vector2d(x[0], x[1]) - b);
  };
  const ugm::LeastSquaresResult r = ugm::least_squares_in_unit_box(residuals, {0.5, 0.5}, step_of, {30, 1e-9, 0.0});
  CHECK(r.best_x[0] == Approx(expected[0]).margin(1e-6));
  CHECK(r.best_x[1] == Approx(expected[1]).margin(1e-6));
  CHECK(r.best_value == Approx((A * expected - b).squaredNorm()).margin(1e-12));
  CHECK(calls == static_cast<int>(seen.size()));  // no point asked for twice
  CHECK(r.points == calls);
  CHECK(r.points <= 30);
  CHECK(r.stopped == "converged");

  // Residuals scaled by their noise (sd 1 here: the offsets above are 0.01-0.02 of it) know their
  // standard errors, (J^T J)^-1: a step smaller than one of them ends the search, where GSL's own
  // tests would go on to the last digit.
  int noisy_calls = 0;
  auto noisy = [&](const std::vector<double>& x) { return ++noisy_calls, Eigen::VectorXd(A * Eigen::Vector2d(x[0], x[1]) - b); };
  const ugm::LeastSquaresResult early = ugm::least_squares_in_unit_box(noisy, {0.5, 0.5}, step_of, {30, 1e-9, 1.0});
  CHECK(early.stopped == "converged");
  CHECK(early.points < r.points);
  CHECK(early.best_x[0] == Approx(expected[0]).margin(0.5));  // within the (large) standard errors
}

TEST_CASE("Gauss-Newton: an exponential decay's rate and amplitude within the budget it is given", "[least squares]") {
  // y = a exp(-k t) at 8 times, the coordinates x = (a / 10, k / 2) in the unit box.
  const double a_true = 6.0, k_true = 0.9;
  std::vector<double> t, y;
  for (int i = 0; i < 8; ++i) t.push_back(0.5 * i), y.push_back(a_true * std::exp(-k_true * 0.5 * i));
  int calls = 0;
  auto residuals = [&](const std::vector<double>& x) {
    ++calls;
    Eigen::VectorXd r(8);
    for (int i = 0; i < 8; ++i) r[i] = 10.0 * x[0] * std::exp(-2.0 * x[1] * t[i]) - y[i];
    return r;
  };
  auto small_step = [](std::size_t, const std::vector<double>&) { return 1e-6; };
  const ugm::LeastSquaresResult r = ugm::least_squares_in_unit_box(residuals, {0.4, 0.3}, small_step, {60, 1e-10, 0.0});
  CHECK(10.0 * r.best_x[0] == Approx(a_true).epsilon(1e-5));
  CHECK(2.0 * r.best_x[1] == Approx(k_true).epsilon(1e-5));
  CHECK(r.stopped == "converged");
  CHECK(calls <= 60);

  // Half the budget is half the work: the search stops before a trial it could not pay the
  // Jacobian of, on a point whose Jacobian it holds.
  calls = 0;
  const ugm::LeastSquaresResult short_one = ugm::least_squares_in_unit_box(residuals, {0.4, 0.3}, small_step, {9, 1e-10, 0.0});
  CHECK(short_one.points <= 9);
  CHECK(calls == short_one.points);
  CHECK(short_one.stopped == "budget");
  CHECK(short_one.best_value < (residuals({0.4, 0.3})).squaredNorm());  // it went downhill all the same
}

TEST_CASE("Gauss-Newton: a minimum beyond a bound is met at the bound, and the objective's error comes out as it went in", "[least squares]") {
  // r(x) = x - 1.4 in one coordinate: the unconstrained minimum lies outside the box.
  auto residuals = [](const std::vector<double>& x) {
    Eigen::VectorXd r(2);
    r << x[0] - 1.4, 0.5 * (x[0] - 1.4);
    return r;
  };
  const ugm::LeastSquaresResult r = ugm::least_squares_in_unit_box(residuals, {0.2}, step_of, {10, 1e-8, 0.0});
  CHECK(r.best_x[0] == Approx(1.0).margin(1e-3));  // approached: the search moves z, x = 1 / (1 + exp(-z))
  CHECK(ugm::forward_difference_point({1.0}, 0, 0.02)[0] == Approx(0.98));  // differences turn inwards at a bound
  CHECK(ugm::forward_difference_point({0.5}, 0, 0.02)[0] == Approx(0.52));

  int calls = 0;
  auto failing = [&](const std::vector<double>& x) -> Eigen::VectorXd {
    if (++calls == 3) throw std::runtime_error("the run at this point went unstable");
    return Eigen::VectorXd::Constant(3, x[0] - 0.7);
  };
  CHECK_THROWS_WITH(ugm::least_squares_in_unit_box(failing, {0.2}, step_of, {12, 1e-8, 0.0}), "the run at this point went unstable");
  CHECK_THROWS_AS(ugm::least_squares_in_unit_box(residuals, {0.2, 0.3}, step_of, {2, 1e-8, 0.0}), std::invalid_argument);  // not even a Jacobian
}
