#include "calib/box_search.hpp"

#include <nlopt.hpp>

#include <exception>
#include <map>
#include <stdexcept>

namespace ugm {

namespace {

const std::map<std::string, nlopt::algorithm>& local_algorithms() {
  static const std::map<std::string, nlopt::algorithm> a{
      {"bobyqa", nlopt::LN_BOBYQA}, {"sbplx", nlopt::LN_SBPLX}, {"cobyla", nlopt::LN_COBYLA}, {"neldermead", nlopt::LN_NELDERMEAD}};
  return a;
}
const std::map<std::string, nlopt::algorithm>& global_algorithms() {
  static const std::map<std::string, nlopt::algorithm> a{{"direct-l", nlopt::GN_DIRECT_L}, {"crs2", nlopt::GN_CRS2_LM}};
  return a;
}

std::string known(const std::map<std::string, nlopt::algorithm>& m) {
  std::string s;
  for (const auto& [name, _] : m) s += (s.empty() ? "" : ", ") + name;
  return s;
}

}  // namespace

void BoxSearchOptions::validate() const {
  if (!local_algorithms().count(algorithm))
    throw std::invalid_argument("--algorithm '" + algorithm + "': unknown; expected one of " + known(local_algorithms()));
  if (global && !global_algorithms().count(global_algorithm))
    throw std::invalid_argument("--global-algorithm '" + global_algorithm + "': unknown; expected one of " + known(global_algorithms()));
}

BoxSearchResult minimise_in_unit_box(const std::function<double(const std::vector<double>&, const std::string&)>& f,
                                     const std::vector<double>& x_start, double f_start, const BoxSearchOptions& options) {
  options.validate();
  const unsigned n = static_cast<unsigned>(x_start.size());
  BoxSearchResult out{x_start, f_start, 0, ""};
  std::string stage = "local";
  // NLopt turns an exception from the objective into its generic failure; the objective's own
  // error (a simulation that failed) is kept here and thrown as it was once the search has stopped.
  std::exception_ptr objective_error;
  struct Thunk {
    std::function<double(const std::vector<double>&)> f;
  } thunk{[&](const std::vector<double>& x) {
    ++out.evaluations;
    double value = 0.0;
    try {
      value = f(x, stage);
    } catch (...) {
      objective_error = std::current_exception();
      throw nlopt::forced_stop();
    }
    if (value < out.best_value) out.best_value = value, out.best_x = x;
    return value;
  }};
  auto rethrow_objective_error = [&] {
    if (objective_error) std::rethrow_exception(objective_error);
  };
  auto call = [](const std::vector<double>& x, std::vector<double>&, void* data) { return static_cast<Thunk*>(data)->f(x); };
  std::vector<double> x = x_start;
  int local_evals = options.max_evals;
  if (options.global && options.max_evals > 1) {
    stage = "global";
    nlopt::opt g(global_algorithms().at(options.global_algorithm), n);
    g.set_lower_bounds(std::vector<double>(n, 0.0));
    g.set_upper_bounds(std::vector<double>(n, 1.0));
    g.set_min_objective(call, &thunk);
    g.set_maxeval(options.max_evals / 2);
    double value = 0.0;
    try {
      g.optimize(x, value);
    } catch (const nlopt::roundoff_limited&) {
    } catch (const nlopt::forced_stop&) {
      rethrow_objective_error();
      throw;
    }
    x = out.best_x;
    local_evals = options.max_evals - out.evaluations;
    stage = "local";
  }
  if (local_evals > 0) {
    nlopt::opt local(local_algorithms().at(options.algorithm), n);
    local.set_lower_bounds(std::vector<double>(n, 0.0));
    local.set_upper_bounds(std::vector<double>(n, 1.0));
    local.set_min_objective(call, &thunk);
    local.set_maxeval(local_evals);
    local.set_xtol_rel(options.xtol_rel);
    local.set_initial_step(std::vector<double>(n, 0.1));
    double value = 0.0;
    try {
      local.optimize(x, value);
    } catch (const nlopt::roundoff_limited&) {
      out.stopped_early = options.algorithm + " stopped on round-off";
    } catch (const nlopt::forced_stop&) {
      rethrow_objective_error();
      throw;
    } catch (const std::runtime_error& failure) {  // nlopt::failure: NLOPT_FAILURE, not a bad argument or memory
      out.stopped_early = options.algorithm + " gave up (" + failure.what() + ", e.g. a cancelling denominator on a noisy objective)";
    }
  }
  return out;
}

}  // namespace ugm
