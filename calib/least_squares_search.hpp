#pragma once
// A fit's search as least squares (issue 17, "the main job in 100 runs"): GSL's trust-region
// Levenberg-Marquardt on the unit box [0, 1]^n, the residual vector itself rather than its sum of
// squares, so that one Jacobian of n points buys a whole Gauss-Newton step where a derivative-free
// search (BOBYQA) needs 2n + 1 points for its first model alone. The Jacobian is by forward
// differences at the fit's steps, through the same memoised objective, and the last accepted
// point's Jacobian is the one the fit's uncertainty uses: nothing is simulated twice.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace ugm {

struct LeastSquaresOptions {
  // Parameter points in all, the start and every Jacobian point included: an iteration costs one
  // trial point and, when the trial is accepted, n more; the search stops before one it could not pay.
  int max_points = 12;
  double xtol = 1e-3;  // GSL's step test, in the unit coordinates
  // Converged when the last accepted step moved every coordinate by less than this many of its
  // standard errors ((J^T J)^-1 of the scaled residuals at the new point): a Gauss-Newton step that
  // small leaves a remainder far below what the data can tell. 0: GSL's tests alone.
  double step_tolerance_se = 1.0;
};

struct LeastSquaresResult {
  std::vector<double> best_x;  // inside the box
  double best_value = 0.0;     // sum of squares there
  int points = 0;              // distinct parameter points evaluated, the start included
  int iterations = 0;
  std::string stopped;         // why the search stopped: "converged", "budget", "no progress"
  std::vector<double> last_step;  // the last accepted step, in the unit coordinates (zero: none accepted)
};

// The forward-difference point of coordinate i at x: x + h e_i, or x - h e_i where that would leave
// the box. The search's Jacobian and the fit's uncertainty at the optimum both take it.
std::vector<double> forward_difference_point(const std::vector<double>& x, std::size_t i, double h);

// residuals(x): the scaled residual vector at x, inside the box (GSL moves z, x = 1 / (1 + exp(-z)),
// so that no step leaves it); step(i, x): the difference step of coordinate i at x, in unit
// coordinates. An exception from `residuals` stops the search and is thrown as it was.
LeastSquaresResult least_squares_in_unit_box(const std::function<Eigen::VectorXd(const std::vector<double>&)>& residuals,
                                             const std::vector<double>& x_start,
                                             const std::function<double(std::size_t, const std::vector<double>&)>& step,
                                             const LeastSquaresOptions& options);

}  // namespace ugm
