#include "calib/least_squares_search.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <stdexcept>

namespace ugm {

namespace {

// What GSL's callbacks share: the memo of points (a forward-difference point of one iteration is
// never simulated twice), the budget, and an error to throw once GSL has returned.
struct SearchState {
  const std::function<Eigen::VectorXd(const std::vector<double>&)>& residuals;
  const std::function<double(std::size_t, const std::vector<double>&)>& step;
  std::size_t n = 0;
  int max_points = 0;
  std::vector<double> z_start, x_start;
  std::vector<std::vector<double>> accepted;  // each point a Jacobian was taken at: the start, then each accepted step
  std::map<std::vector<double>, Eigen::VectorXd> memo;
  bool budget_spent = false;
  std::exception_ptr error;

  int points() const { return static_cast<int>(memo.size()); }

  const Eigen::VectorXd& at(const std::vector<double>& x) {
    auto it = memo.find(x);
    if (it == memo.end()) it = memo.emplace(x, residuals(x)).first;
    return it->second;
  }
};

// GSL searches an unbounded z; the box is x = 1 / (1 + exp(-z)) of it. A trial step past a bound
// is then a point near the bound that GSL's model of the cost knows about, where a clamp would show
// it the bound's residuals under another name and its damping could never shrink the step inside.
double box_of(double z) { return 1.0 / (1.0 + std::exp(-z)); }
double unbounded_of(double x) {
  constexpr double edge = 1e-6;  // a start on a bound: just inside it
  x = std::clamp(x, edge, 1.0 - edge);
  return std::log(x / (1.0 - x));
}

// The start is given in x and kept exactly (its runs are recorded under its values, and the
// round trip through z could move its last bit).
std::vector<double> inside_box(const gsl_vector* v, const std::vector<double>& z_start, const std::vector<double>& x_start) {
  std::vector<double> x(v->size);
  for (std::size_t i = 0; i < v->size; ++i) {
    const double z = gsl_vector_get(v, i);
    x[i] = z == z_start[i] ? std::clamp(x_start[i], 0.0, 1.0) : box_of(z);
  }
  return x;
}

// Codes GSL passes back up from a callback; both stop the iteration where it is.
constexpr int stop_for_budget = GSL_EMAXITER;
constexpr int stop_for_error = GSL_EBADFUNC;

int residual_callback(const gsl_vector* v, void* data, gsl_vector* f) {
  auto& s = *static_cast<SearchState*>(data);
  const std::vector<double> x = inside_box(v, s.z_start, s.x_start);
  // A trial is taken only when its Jacobian could be paid too: the point the search ends on always
  // has one, and the fit's uncertainty simulates nothing more.
  if (!s.memo.count(x) && s.points() + 1 + static_cast<int>(s.n) > s.max_points) {
    s.budget_spent = true;
    return stop_for_budget;
  }
  try {
    const Eigen::VectorXd& r = s.at(x);
    for (Eigen::Index k = 0; k < r.size(); ++k) gsl_vector_set(f, static_cast<std::size_t>(k), r[k]);
  } catch (...) {
    s.error = std::current_exception();
    return stop_for_error;
  }
  return GSL_SUCCESS;
}

int jacobian_callback(const gsl_vector* v, void* data, gsl_matrix* J) {
  auto& s = *static_cast<SearchState*>(data);
  const std::vector<double> x = inside_box(v, s.z_start, s.x_start);
  s.accepted.push_back(x);
  try {
    const Eigen::VectorXd r0 = s.at(x);
    for (std::size_t i = 0; i < s.n; ++i) {
      const std::vector<double> xi = forward_difference_point(x, i, s.step(i, x));
      const Eigen::VectorXd& ri = s.at(xi);
      // The difference is taken in x, at the points the fit's uncertainty takes again; dx/dz = x (1 - x).
      const double dz = (xi[i] - x[i]) / (x[i] * (1.0 - x[i]));
      for (Eigen::Index k = 0; k < r0.size(); ++k) gsl_matrix_set(J, static_cast<std::size_t>(k), i, (ri[k] - r0[k]) / dz);
    }
  } catch (...) {
    s.error = std::current_exception();
    return stop_for_error;
  }
  return GSL_SUCCESS;
}

}  // namespace

std::vector<double> forward_difference_point(const std::vector<double>& x, std::size_t i, double h) {
  std::vector<double> out = x;
  out[i] = x[i] + h <= 1.0 ? x[i] + h : x[i] - h;
  return out;
}

LeastSquaresResult least_squares_in_unit_box(const std::function<Eigen::VectorXd(const std::vector<double>&)>& residuals,
                                             const std::vector<double>& x_start,
                                             const std::function<double(std::size_t, const std::vector<double>&)>& step,
                                             const LeastSquaresOptions& options) {
  const std::size_t n = x_start.size();
  if (n == 0) throw std::invalid_argument("least squares: nothing to fit");
  if (options.max_points < static_cast<int>(n) + 1)
    throw std::invalid_argument("--max-evals " + std::to_string(options.max_points) + ": gauss-newton needs at least " + std::to_string(n + 1) +
                                " points (the start and its Jacobian of " + std::to_string(n) + ")");
  SearchState s{residuals, step, n, options.max_points, {}, x_start, {}, {}, false, nullptr};
  for (std::size_t i = 0; i < n; ++i) s.z_start.push_back(unbounded_of(x_start[i]));
  const std::size_t m = static_cast<std::size_t>(s.at(x_start).size());
  if (m < n) throw std::invalid_argument("least squares: " + std::to_string(m) + " residuals cannot fix " + std::to_string(n) + " parameters");

  gsl_multifit_nlinear_parameters parameters = gsl_multifit_nlinear_default_parameters();
  parameters.trs = gsl_multifit_nlinear_trs_dogleg;
  parameters.scale = gsl_multifit_nlinear_scale_levenberg;
  parameters.solver = gsl_multifit_nlinear_solver_qr;
  using Workspace = std::unique_ptr<gsl_multifit_nlinear_workspace, decltype(&gsl_multifit_nlinear_free)>;
  Workspace w(gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &parameters, m, n), &gsl_multifit_nlinear_free);
  if (!w) throw std::runtime_error("least squares: GSL could not allocate its workspace");
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = residual_callback;
  fdf.df = jacobian_callback;
  fdf.fvv = nullptr;
  fdf.n = m;
  fdf.p = n;
  fdf.params = &s;
  using Vector = std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)>;
  Vector x0(gsl_vector_alloc(n), &gsl_vector_free);
  for (std::size_t i = 0; i < n; ++i) gsl_vector_set(x0.get(), i, s.z_start[i]);

  // GSL reports a callback's refusal through its error handler as well as its return code; the
  // handler is the process's, so it is switched off for the search alone and put back after.
  gsl_error_handler_t* previous_handler = gsl_set_error_handler_off();
  LeastSquaresResult out;
  int status = gsl_multifit_nlinear_init(x0.get(), &fdf, w.get());
  using Matrix = std::unique_ptr<gsl_matrix, decltype(&gsl_matrix_free)>;
  Matrix covariance(gsl_matrix_alloc(n, n), &gsl_matrix_free);
  Vector z_before(gsl_vector_alloc(n), &gsl_vector_free);
  while (status == GSL_SUCCESS) {
    gsl_vector_memcpy(z_before.get(), gsl_multifit_nlinear_position(w.get()));
    status = gsl_multifit_nlinear_iterate(w.get());
    if (status != GSL_SUCCESS) break;
    ++out.iterations;
    int info = 0;
    if (gsl_multifit_nlinear_test(options.xtol, 1e-10, 0.0, &info, w.get()) == GSL_SUCCESS) {
      out.stopped = "converged";
      break;
    }
    if (options.step_tolerance_se > 0.0 && gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w.get()), 1e-12, covariance.get()) == GSL_SUCCESS) {
      bool within = true;
      for (std::size_t i = 0; i < n; ++i) {
        const double dz = gsl_vector_get(gsl_multifit_nlinear_position(w.get()), i) - gsl_vector_get(z_before.get(), i);
        within = within && std::abs(dz) <= options.step_tolerance_se * std::sqrt(gsl_matrix_get(covariance.get(), i, i));
      }
      if (within) {
        out.stopped = "converged";
        break;
      }
    }
  }
  gsl_set_error_handler(previous_handler);
  if (s.error) std::rethrow_exception(s.error);
  if (out.stopped.empty()) out.stopped = s.budget_spent ? "budget" : status == GSL_ENOPROG ? "no progress" : gsl_strerror(status);
  out.best_x = inside_box(gsl_multifit_nlinear_position(w.get()), s.z_start, s.x_start);
  out.best_value = s.at(out.best_x).squaredNorm();
  out.points = s.points();
  out.last_step.assign(n, 0.0);
  if (s.accepted.size() >= 2)
    for (std::size_t i = 0; i < n; ++i) out.last_step[i] = s.accepted.back()[i] - s.accepted[s.accepted.size() - 2][i];
  return out;
}

}  // namespace ugm
