#include "calib/calibration.hpp"

#include "core/model_registry.hpp"

#include <gsl/gsl_cdf.h>

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <numeric>

#include "calib/instrument_reading.hpp"
#include "calib/joint_objective.hpp"
#include "calib/box_search.hpp"
#include "calib/least_squares_search.hpp"
#include "calib/fit_uncertainty.hpp"
#include "calib/measured_band.hpp"
#include "calib/run_database.hpp"
#include "core/build_version.hpp"
#include "core/number_text.hpp"
#include "io/packing_store.hpp"
#include "core/physics_version.hpp"

namespace ugm {

namespace {

BoxSearchOptions search_options_of(const FitSpec& spec) {
  return {spec.algorithm, spec.global, spec.global_algorithm, spec.max_evals, spec.xtol_rel};
}

Bounds bounds_of(const FitSpec& spec, const std::string& name) {
  const auto it = spec.bounds.find(name);
  return it == spec.bounds.end() ? default_bounds(name) : it->second;
}

}  // namespace

double jacobian_step(double value, const Bounds& bounds, double relative) {
  return relative * std::max(std::abs(value), 0.05 * (bounds.upper - bounds.lower));
}

Bounds default_bounds(const std::string& name) {
  const ParameterDeclaration* d = builtin_model_registry().find_parameter(name);
  if (!d) throw std::invalid_argument("unknown parameter '" + name + "'; expected one of " + builtin_model_registry().parameter_names_text());
  return {d->search_lower, d->search_upper};
}

ModelParameters stepped_within_bounds(ModelParameters p, const ModelParameters& from, const std::vector<std::string>& names,
                                      const Eigen::VectorXd& delta) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    const Bounds b = default_bounds(names[i]);
    p.set(names[i], std::clamp(from.value(names[i]) + delta(static_cast<Eigen::Index>(i)), b.lower, b.upper));
  }
  return p;
}

void FitSpec::validate() const {
  if (fit.empty()) throw std::invalid_argument("--fit: no parameter to fit; expected e.g. E_GPa,sigma_w_MPa,cw");
  for (std::size_t i = 0; i < fit.size(); ++i) {
    const Bounds b = bounds_of(*this, fit[i]);
    const auto chosen = start.declarations();
    if (std::none_of(chosen.begin(), chosen.end(), [&](const ParameterDeclaration& d) { return d.name == fit[i]; }))
      throw std::invalid_argument("--fit " + fit[i] + ": not a parameter of the model chosen (failure " + start.failure + ", weakening " +
                                  start.weakening + ", fragments " + start.fragments + "); it belongs to " +
                                  builtin_model_registry().declared_by(fit[i]));
    for (const auto& d : builtin_model_registry().variant(ModelRole::instrument, start.instrument).parameters)
      if (d.name == fit[i] && !search_instrument)
        throw std::invalid_argument("--fit " + fit[i] + ": an instrument parameter acts on the measured record, which a fit reads once; "
                                    "fix it with --set (ugmcalib diagnose is to fit it)");
    const double x = start.value(fit[i]);
    if (!(b.lower < b.upper))
      throw std::invalid_argument("bounds of " + fit[i] + ": [" + number_text(b.lower) + ", " + number_text(b.upper) + "]; expected lower < upper");
    if (x < b.lower || x > b.upper)
      throw std::invalid_argument("start point " + fit[i] + " = " + number_text(x) + " lies outside its bounds [" + number_text(b.lower) + ", " +
                                  number_text(b.upper) + "]");
    for (std::size_t j = 0; j < i; ++j)
      if (fit[j] == fit[i]) throw std::invalid_argument("--fit names " + fit[i] + " twice");
  }
  for (const auto& [name, _] : bounds)
    if (std::find(fit.begin(), fit.end(), name) == fit.end()) {
      start.value(name);  // unknown names fail here
    }
  start.validate();
  if (seeds < 1) throw std::invalid_argument("--seeds " + std::to_string(seeds) + ": expected K >= 1 seed pairs per parameter point");
  if (max_evals < 0) throw std::invalid_argument("--max-evals " + std::to_string(max_evals) + ": expected 0 (uncertainty at the start point only) or more");
  if (!(jacobian_step_relative > 0.0 && jacobian_step_relative <= 0.5))
    throw std::invalid_argument("--jacobian-step " + number_text(jacobian_step_relative) + ": expected a fraction of each value in (0, 0.5]");
  if (algorithm == "gauss-newton") {
    if (global) throw std::invalid_argument("--global: the global stage goes before a derivative-free local search (bobyqa, sbplx, cobyla, neldermead), not gauss-newton");
    if (max_evals > 0 && max_evals < static_cast<int>(fit.size()) + 1)
      throw std::invalid_argument("--max-evals " + std::to_string(max_evals) + ": gauss-newton needs at least " + std::to_string(fit.size() + 1) +
                                  " points (the start and its Jacobian), or 0 for no search");
    return;
  }
  try {
    search_options_of(*this).validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " or gauss-newton");
  }
}

int default_max_evals(const std::string& algorithm, std::size_t fitted) {
  return algorithm == "gauss-newton" ? 5 * (static_cast<int>(fitted) + 1) : 40;
}

void check_fit_experiments(const std::vector<Experiment>& experiments) {
  if (experiments.empty()) throw std::invalid_argument("fit: no experiment given; expected --experiment ID (repeatable)");
  for (std::size_t a = 0; a < experiments.size(); ++a)
    for (std::size_t b = 0; b < a; ++b)
      if (experiments[a].id == experiments[b].id)
        throw std::invalid_argument("--experiment " + experiments[a].id + " is given twice; each experiment enters the objective once");
}

std::string fit_name_of(const std::vector<Experiment>& experiments) {
  std::string name;
  for (const Experiment& e : experiments) name += (name.empty() ? "" : "_and_") + e.id;
  return name;
}

FitResult run_fit(const RunPlace& database, const Experiment& experiment, const FitSpec& spec,
                  const std::function<void(const FitProgress&)>& progress) {
  return run_fit(database, std::vector<Experiment>{experiment}, spec, progress);
}

FitResult run_fit(const RunPlace& database, const std::vector<Experiment>& experiments, const FitSpec& spec,
                  const std::function<void(const FitProgress&)>& progress) {
  spec.validate();
  check_fit_experiments(experiments);
  const std::size_t n_exp = experiments.size();
  const bool joint = n_exp > 1;
  // The record as the start point's instrument reads it (and as each point's does, where an
  // instrument parameter is searched).
  JointObjective objective(database, experiments, spec.objective, spec.start, spec.seeds, spec.run, spec.parallel_seeds);
  const std::string fit_name = fit_name_of(experiments);
  const auto start_time = std::chrono::steady_clock::now();
  const std::size_t n = spec.fit.size();
  std::vector<Bounds> bounds;
  for (const auto& name : spec.fit) bounds.push_back(bounds_of(spec, name));

  auto to_parameters = [&](const std::vector<double>& x) {
    ModelParameters p = spec.start;
    for (std::size_t i = 0; i < n; ++i)
      p.set(spec.fit[i], bounds[i].lower + std::clamp(x[i], 0.0, 1.0) * (bounds[i].upper - bounds[i].lower));
    return p;
  };

  std::vector<std::string> ids;
  for (const Experiment& e : experiments) ids.push_back(e.id);
  nlohmann::ordered_json arguments = {{"experiment", fit_name}, {"fit", spec.fit}, {"start", parameters_json(spec.start)},
                                      {"seeds", spec.seeds}, {"algorithm", spec.algorithm}, {"global", spec.global},
                                      {"max_evals", spec.max_evals}, {"objective", spec.objective.to_json()}};
  if (joint) arguments["experiments"] = ids;
  RunDatabase db(database.file);
  const std::int64_t study = db.begin_study("calibration", fit_name, arguments);

  FitResult result;
  double best_objective = HUGE_VAL;
  std::vector<double> best_x;
  std::string stage = "local";
  std::vector<std::int64_t> all_runs;
  std::string stopped_early;

  // Every point's runs are linked to the study under their role, once (the objective memoises).
  auto evaluate = [&](const ModelParameters& p, const std::string& role, bool pool_seed_scatter = false) -> const JointObjective::Point& {
    return objective.evaluate(
        p,
        [&](const SeedRuns& runs) {
          result.runs_simulated += runs.simulated;
          result.runs_reused += runs.reused;
          for (std::int64_t id : runs.run_ids) {
            db.link_study_run(study, id, role);
            all_runs.push_back(id);
          }
        },
        pool_seed_scatter);
  };

  best_objective = evaluate(spec.start, "start", /*pool_seed_scatter=*/true).residuals.sum_of_squares();
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = (spec.start.value(spec.fit[i]) - bounds[i].lower) / (bounds[i].upper - bounds[i].lower);
  best_x = x;  // the start point stands until a search finds better (or when max_evals is 0)
  const bool gauss_newton = spec.algorithm == "gauss-newton" && spec.max_evals > 0;
  std::vector<double> last_unit_step;  // Gauss-Newton's last step when its budget stopped it
  auto unit_step = [&](std::size_t i, const std::vector<double>& at) {
    const double width = bounds[i].upper - bounds[i].lower;
    return jacobian_step(bounds[i].lower + std::clamp(at[i], 0.0, 1.0) * width, bounds[i], spec.jacobian_step_relative) / width;
  };
  try {
    // One point of the search: its residuals, the best so far and the progress line.
    auto evaluate_point = [&](const std::vector<double>& at, const std::string& stage_now) -> const Residuals& {
      const ModelParameters p = to_parameters(at);
      ++result.evaluations;
      stage = stage_now;
      const Residuals& r = evaluate(p, "evaluation").residuals;
      const double value = r.sum_of_squares();
      if (value < best_objective) best_objective = value, best_x = at;
      if (progress) {
        FitProgress f;
        f.evaluation = result.evaluations;
        f.max_evaluations = spec.max_evals;
        f.objective = value;
        f.best_objective = best_objective;
        f.best = to_parameters(best_x);
        f.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
        f.stage = stage;
        progress(f);
      }
      return r;
    };
    auto objective_at = [&](const std::vector<double>& at, const std::string& stage_now) { return evaluate_point(at, stage_now).sum_of_squares(); };
    if (gauss_newton) {
      auto residuals_at = [&](const std::vector<double>& at) -> Eigen::VectorXd {
        const std::vector<double>& r = evaluate_point(at, "gauss-newton").values;
        return Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
      };
      const LeastSquaresResult ls = least_squares_in_unit_box(residuals_at, x, unit_step, {spec.max_evals, spec.xtol_rel});
      best_x = ls.best_x;  // the last accepted point, whose Jacobian the search holds
      best_objective = ls.best_value;
      if (ls.stopped == "no progress") stopped_early = "gauss-newton made no progress (every trial step raised the objective)";
      if (ls.stopped == "budget") last_unit_step = ls.last_step;
    } else if (spec.max_evals > 0) {
      stopped_early = minimise_in_unit_box(objective_at, x, best_objective, search_options_of(spec)).stopped_early;
    }
  } catch (const std::exception& error) {
    db.finish_study(study, "failed", {{"error", error.what()}});
    throw;
  }

  // The answer and its uncertainty: central differences of the residuals around the optimum. After
  // Gauss-Newton they are taken in the unit coordinates, so that one side of each is the search's
  // own forward-difference point there (recorded: n points more, not 2n).
  const ModelParameters best = to_parameters(best_x);
  const JointObjective::Point& at_best = evaluate(best, "optimum");
  const Eigen::Index m_res = static_cast<Eigen::Index>(at_best.residuals.values.size());
  Eigen::MatrixXd J(m_res, static_cast<Eigen::Index>(n));
  std::vector<double> steps(n);
  stage = "jacobian";
  for (std::size_t i = 0; i < n; ++i) {
    ModelParameters plus = best, minus = best;
    if (gauss_newton) {
      // The search's forward point and its mirror: a one-sided slope of a curve whose Bg moves by
      // whole fractures was the larger part of Gauss-Newton's wider intervals (results/coverage-study.md).
      const double h = unit_step(i, best_x);
      const std::vector<double> ahead = forward_difference_point(best_x, i, h);
      std::vector<double> behind = best_x;
      behind[i] = ahead[i] > best_x[i] ? std::max(0.0, best_x[i] - h) : std::min(1.0, best_x[i] + h);
      plus = to_parameters(ahead);
      minus = to_parameters(behind);
    } else {
      const double value = best.value(spec.fit[i]);
      const double h = jacobian_step(value, bounds[i], spec.jacobian_step_relative);
      plus.set(spec.fit[i], std::min(bounds[i].upper, value + h));
      minus.set(spec.fit[i], std::max(bounds[i].lower, value - h));
    }
    const Residuals& rp = evaluate(plus, "jacobian").residuals;
    const Residuals& rm = evaluate(minus, "jacobian").residuals;
    const double dp = plus.value(spec.fit[i]) - minus.value(spec.fit[i]);
    for (Eigen::Index k = 0; k < m_res; ++k) J(k, static_cast<Eigen::Index>(i)) = (rp.values[k] - rm.values[k]) / dp;
    steps[i] = 0.5 * std::abs(dp);
    if (progress) {
      FitProgress f;
      f.evaluation = result.evaluations;
      f.max_evaluations = spec.max_evals;
      f.objective = f.best_objective = best_objective;
      f.best = best;
      f.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
      f.stage = "jacobian " + spec.fit[i];
      progress(f);
    }
  }
  const double chi2 = at_best.residuals.sum_of_squares();
  const double dof = std::max(1.0, double(m_res) - double(n));
  const double scale = std::max(1.0, chi2 / dof);  // a misfit larger than the scatter widens the intervals
  // Student t: the residual scales are estimated from n + K - 2 degrees of freedom, not known (in a
  // joint fit each experiment's scales from its own; the fewest set the quantile).
  double scale_dof = HUGE_VAL;
  for (const MeasuredTargets& t : objective.targets()) scale_dof = std::min(scale_dof, t.degrees_of_freedom());
  const double t_quantile = gsl_cdf_tdist_Pinv(0.975, scale_dof);
  std::vector<FittedParameter> fitted;
  for (std::size_t i = 0; i < n; ++i) fitted.push_back({spec.fit[i], best.value(spec.fit[i]), bounds[i], steps[i]});
  const LinearisedUncertainty uncertainty =
      linearised_uncertainty(J, at_best.residuals.repetitions, spec.seeds, scale, t_quantile, fitted);
  nlohmann::ordered_json parameters;
  for (const ParameterDeclaration& declared : best.declarations()) {
    const std::string& name = declared.name;
    const auto pos = std::find(spec.fit.begin(), spec.fit.end(), name);
    const double value = best.value(name);
    if (pos == spec.fit.end()) {
      parameters[name] = {{"value", value}, {"fitted", false}, {"stderr", nullptr}, {"ci95", nullptr}};
      continue;
    }
    const std::size_t i = static_cast<std::size_t>(pos - spec.fit.begin());
    const ParameterInterval& u = uncertainty.parameters[i];
    if (u.identifiable)
      parameters[name] = {{"value", value}, {"fitted", true}, {"stderr", u.stderr_}, {"ci95", {u.ci95_lower, u.ci95_upper}},
                          {"identifiable", true}, {"jacobian_step", steps[i]}, {"stderr_unlimited_seeds", u.stderr_unlimited_seeds}};
    else
      parameters[name] = {{"value", value}, {"fitted", true}, {"stderr", nullptr}, {"ci95", nullptr}, {"identifiable", false},
                          {"jacobian_step", steps[i]}};
  }
  if (best.failure != builtin_model_registry().base_variant(ModelRole::failure)) parameters["failure"] = best.failure;
  if (best.instrument != builtin_model_registry().base_variant(ModelRole::instrument)) parameters["instrument"] = best.instrument;
  parameters["weakening"] = best.weakening;
  parameters["fragments"] = best.fragments;

  // Seed scatter at the optimum beside the experimental scatter, per experiment.
  std::vector<std::int64_t> best_ids;
  std::vector<nlohmann::ordered_json> by_experiment;
  for (std::size_t e = 0; e < n_exp; ++e) {
    const SeedRuns& point = at_best.runs[e];
    const MeasuredTargets& t = objective.targets_at(best)[e];
    std::vector<double> bg_seeds;
    for (const RunResult& r : point.runs) bg_seeds.push_back(r.bg_percent);
    const BgSpread bg_at_optimum = bg_spread(bg_seeds);
    nlohmann::ordered_json level_scatter = nlohmann::ordered_json::array();
    for (std::size_t l = 0; l < t.levels_N.size(); ++l) {
      std::vector<double> u;
      for (const RunResult& r : point.runs) u.push_back(simulated_compression_at(r, t.levels_N[l]));
      const double mean = std::accumulate(u.begin(), u.end(), 0.0) / double(u.size());
      double var = 0.0;
      for (double v : u) var += (v - mean) * (v - mean);
      level_scatter.push_back({{"force_kN", t.levels_N[l] / 1e3},
                               {"simulated_mean_mm", 1e3 * mean},
                               {"simulated_seed_sd_mm", u.size() > 1 ? 1e3 * std::sqrt(var / double(u.size() - 1)) : 0.0},
                               {"measured_mean_mm", 1e3 * t.compression_mean_m[l]},
                               {"measured_sd_mm", 1e3 * t.compression_measured_sd_m[l]},
                               {"sd_used_mm", 1e3 * t.compression_sd_m[l]}});
    }
    nlohmann::ordered_json block;
    block["experiment"] = experiments[e].id;
    block["seed_scatter_at_optimum"] = {{"bg_mean_percent", bg_at_optimum.mean_percent}, {"bg_seed_sd_percent", bg_at_optimum.stddev_percent},
                                        {"bg_measured_mean_percent", t.bg_mean_percent},
                                        {"bg_measured_sd_percent", t.bg_measured_sd_percent},
                                        {"bg_sd_used_percent", t.bg_sd_percent}, {"levels", level_scatter}};
    block["measured"] = t.to_json();
    block["optimum_run_ids"] = point.run_ids;
    best_ids.insert(best_ids.end(), point.run_ids.begin(), point.run_ids.end());
    by_experiment.push_back(std::move(block));
    result.experiments.push_back({experiments[e].id, t, point.runs});
  }
  std::sort(all_runs.begin(), all_runs.end());
  all_runs.erase(std::unique(all_runs.begin(), all_runs.end()), all_runs.end());
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();

  nlohmann::ordered_json residual_json = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < at_best.residuals.values.size(); ++k)
    residual_json.push_back({{"name", at_best.residuals.names[k]}, {"value", at_best.residuals.values[k]}});
  nlohmann::ordered_json out;
  out["experiment"] = fit_name;
  if (joint) out["experiments"] = ids;
  out["parameters"] = parameters;
  out["fitted"] = spec.fit;
  out["correlation"] = {{"names", spec.fit}, {"matrix", uncertainty.correlation}};
  out["uncertainty_method"] = "linearised: covariance (J^T J)^-1 of the scaled residuals, J by " +
                              std::string(gauss_newton ? "central differences (one side the Gauss-Newton search's last forward point)" : "central differences") +
                              " with steps of " + number_text(100 * spec.jacobian_step_relative) + " % of each value, times max(1, chi2 / dof); 95 % intervals +- t(0.975, " + number_text(scale_dof) + ") se = +- " +
                              number_text(std::round(t_quantile * 1000) / 1000) + " se, clipped to the bounds; stderr_unlimited_seeds: the same with the simulated means exact (each residual's scale sd sqrt(1/n) instead of sd sqrt(1/n + 1/K)), the floor that the measured repetitions set";
  out["warnings"] = uncertainty.warnings;
  if (!stopped_early.empty()) out["warnings"].push_back("the search stopped before its tolerance: " + stopped_early + "; the best point found stands");
  // A search its budget stopped while it still moved by a good part of an interval has not
  // converged: the interval is about a point short of the optimum (the coverage study's misses).
  for (std::size_t i = 0; i < last_unit_step.size(); ++i) {
    const ParameterInterval& u = uncertainty.parameters[i];
    const double moved = std::abs(last_unit_step[i]) * (bounds[i].upper - bounds[i].lower);
    if (u.identifiable && u.stderr_ > 0.0 && moved > 0.5 * u.stderr_)
      out["warnings"].push_back("gauss-newton stopped at its budget of " + std::to_string(spec.max_evals) + " points while " + spec.fit[i] + " still moved by " +
                                number_text(std::round(moved / u.stderr_ * 100) / 100) +
                                " standard errors in its last step: the fit may not have converged; --max-evals " +
                                std::to_string(spec.max_evals + static_cast<int>(n) + 1) + " or more, or --start nearer (e.g. --params this file)");
  }
  out["objective"] = chi2;
  out["chi2_per_dof"] = chi2 / dof;
  out["residuals"] = residual_json;
  out["evaluations"] = result.evaluations;
  out["dem_runs"] = all_runs.size();
  out["runs_simulated"] = result.runs_simulated;
  out["runs_reused"] = result.runs_reused;
  out["seeds"] = {{"count", spec.seeds}, {"packing", nlohmann::ordered_json::array()}, {"strength", nlohmann::ordered_json::array()}};
  for (const SeedPair& pair : fit_seed_pairs(spec.seeds)) out["seeds"]["packing"].push_back(pair.packing), out["seeds"]["strength"].push_back(pair.strength);
  // One experiment: its scatter and measurements at the top level (as ever); several: one block each.
  if (!joint) out["seed_scatter_at_optimum"] = by_experiment[0]["seed_scatter_at_optimum"];
  out["algorithm"] = spec.global ? spec.global_algorithm + " then " + spec.algorithm : spec.algorithm;
  out["max_evals"] = spec.max_evals;
  nlohmann::ordered_json bounds_json;
  for (std::size_t i = 0; i < n; ++i) bounds_json[spec.fit[i]] = {bounds[i].lower, bounds[i].upper};
  out["bounds"] = bounds_json;
  out["start"] = parameters_json(spec.start);
  out["objective_definition"] = spec.objective.to_json();
  if (joint)
    out["by_experiment"] = by_experiment;
  else
    out["measured"] = by_experiment[0]["measured"];
  out["optimum_run_ids"] = best_ids;
  out["optimum_run_keys"] = db.simulation_keys(best_ids);
  out["run_ids"] = all_runs;  // ids of `database`; the keys find the same runs in any database
  out["run_keys"] = db.simulation_keys(all_runs);
  out["study_id"] = study;
  out["database"] = database.file.string();
  out["wall_s"] = wall_s;
  out["code_version"] = build_version();
  out["physics_version"] = physics_version;
  // How the model's specimens were prepared (the fit's parameters hold for this preparation).
  out["packing_version"] = generator_version_of(spec.run.preparation);
  out["preparation"] = preparation_json(spec.run.preparation);
  if (!spec.run.default_speed_control()) out["target_inertial_number"] = spec.run.target_inertial_number;
  db.finish_study(study, "done", out);

  result.json = out;
  result.best = best;
  result.targets = result.experiments.front().targets;
  result.best_runs = result.experiments.front().best_runs;
  return result;
}

SeedRuns simulate_seeds(const RunPlace& database, const Experiment& experiment, const ModelParameters& parameters,
                        const FitSpec& spec) {
  return simulate_seed_pairs(database, experiment, parameters, fit_seed_pairs(spec.seeds), spec.run, spec.parallel_seeds);
}

}  // namespace ugm
