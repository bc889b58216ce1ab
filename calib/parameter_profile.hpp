#pragma once
// A candidate of the diagnosis whose effect is far from linear in its parameter, estimated by its
// profile instead of one Gauss-Newton step: at each value of a grid over its search range, the
// calibration set's runs with the parameter there (K seed pairs each, common random numbers) and
// the base parameters moved by Gauss-Newton steps from the screening's Jacobian (profile_steps),
// so each value's chi2 is the best the base parameters can do with it (to first order). The
// estimate is the value of the smallest chi2 and its 95 % interval the values within
// chi2(1, 0.95) = 3.84 of it (a profile likelihood ratio).
//
// Which and why (is_profiled_parameter):
// - max_fractures, a count: its effect saturates (few particles fracture a third time), so one
//   linear step from the base undershoots it: on the 8 x 8 mini design the step said 1.85 +- 0.47
//   for a planted 5 (results/diagnosis-power-study.md). Its grid: every count from the base up.
// - mu_wall: the wall takes a share of the load that grows as 1 - exp(-4 K mu_wall H / D) (Janssen),
//   and E trades with it along a long, curved valley: on one size at two heights a planted 0.1
//   fitted best with mu_wall held there (E 44.5 GPa for the 45 that made the data), but the
//   extended fit from one step (0.47) stopped on the flat at 0.49, its linearised interval
//   [0.37, 0.60] far too narrow (results/diagnosis-power-study.md). Its grid: 7 values evenly over
//   its search range and the base value (whose runs are the fit's).
// Between grid values a continuous interval's ends are interpolated linearly in chi2; a grid value
// whose runs failed counts as inside (it cannot be ruled out).

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "calib/joint_objective.hpp"
#include "core/model_parameters.hpp"

namespace ugm {

inline constexpr double profile_chi2_95 = 3.841458820694124;  // chi2 with 1 degree of freedom, its 95 % quantile
// Gauss-Newton steps of the base parameters at each profiled value, each from the residuals where
// the last one led (the screening's Jacobian throughout: a chord iteration). Two, since one step
// from the base is too short where E moves by half (mu_wall 0 on one size at two heights: chi2 46
// after one step, against 7.5 at 0.2); each step after the first costs K runs per calibration
// experiment and value.
inline constexpr int profile_steps = 2;

// Whether the diagnosis profiles the candidate's parameter (above) instead of stepping it.
bool is_profiled_parameter(const std::string& name);

// The values profiled: a count's every whole number from the base to `upper`; a continuous
// parameter's 7 values evenly over [lower, upper] and the base value, in increasing order.
std::vector<double> profile_grid(double base, double lower, double upper, bool whole_number);

struct ProfileInterval {
  std::size_t best = 0;         // the index of the smallest chi2
  double low = 0.0, high = 0.0;
};
// The profile likelihood ratio's interval over `values` (increasing) and their chi2 (NAN: not
// evaluated, inside): a count's every value within `threshold` of the best; a continuous one's
// ends where chi2 crosses best + threshold, linear between grid values, the grid's ends where it
// never does. Throws when no chi2 is finite.
ProfileInterval profile_interval(const std::vector<double>& values, const std::vector<double>& chi2, bool whole_number,
                                 double threshold = profile_chi2_95);

struct ParameterProfile {
  struct Row {
    double value = 0.0;
    double chi2 = 0.0;     // after the base parameters' Gauss-Newton step; NAN where a run failed
    std::string failed;    // why the value could not be evaluated (a run failed the rate check)
  };
  std::string parameter;
  bool whole_number = false;
  std::vector<Row> rows;   // in increasing order of value
  double best = 0.0, low = 0.0, high = 0.0;
  ModelParameters start;   // the best value with the base parameters at their step there: the refit's start
  nlohmann::ordered_json to_json() const;
};

// calibration: the objective over the calibration set alone, its scales pooled at the base fit;
// at_base: the fit's model with the candidate's variant chosen (the base model bit for bit);
// values: profile_grid's; J: the calibration set's rows of the screening's base directions
// (d residuals / d fitted). Throws when no value could be evaluated, or when J's rows do not
// match the objective's.
ParameterProfile profile_parameter(JointObjective& calibration, const ModelParameters& at_base, const std::string& parameter,
                                   const std::vector<double>& values, const std::vector<std::string>& fitted, const Eigen::MatrixXd& J,
                                   const std::function<void(const SeedRuns&)>& landed = {});

}  // namespace ugm
