#include "calib/misfit_signature.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "calib/score_test.hpp"
#include "core/number_text.hpp"
#include "core/units.hpp"

namespace ugm {

std::vector<std::string> MisfitSignature::beyond_noise() const {
  std::vector<std::string> names;
  for (const GroupTest& g : groups)
    if (g.beyond_noise()) names.push_back(g.name);
  return names;
}

std::string MisfitSignature::verdict() const {
  auto describe = [](const GroupTest& g) {
    char text[160];
    if (g.dof == 1)
      std::snprintf(text, sizeof text, "%s (z^2 %.3g, p %.2g)", g.name.c_str(), g.statistic, g.p_value);
    else
      std::snprintf(text, sizeof text, "%s (chi2 %.3g on %d, p %.2g)", g.name.c_str(), g.statistic, g.dof, g.p_value);
    return std::string(text);
  };
  std::string missed, rest;
  for (const GroupTest& g : groups) {
    std::string& list = g.beyond_noise() ? missed : rest;
    list += (list.empty() ? "" : ", ") + describe(g);
  }
  if (missed.empty()) return experiment + ": no misfit beyond the noise: " + rest;
  return experiment + ": misses beyond the noise in " + missed + (rest.empty() ? "" : "; within it: " + rest);
}

nlohmann::ordered_json MisfitSignature::to_json() const {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const ObservableMisfit& o : observables) {
    nlohmann::ordered_json row = {{"observable", o.name}, {"unit", o.unit}};
    const nlohmann::ordered_json test = o.test.to_json();
    for (const auto& [key, value] : test.items()) row[key] = value;
    row["p_value"] = o.p_value;
    rows.push_back(row);
  }
  nlohmann::ordered_json group_rows = nlohmann::ordered_json::array();
  for (const GroupTest& g : groups)
    group_rows.push_back({{"group", g.name}, {"statistic", g.statistic}, {"dof", g.dof}, {"p_value", g.p_value}, {"p_holm", g.p_holm},
                          {"beyond_noise", g.beyond_noise()}});
  return {{"experiment", experiment},
          {"verdict", verdict()},
          {"beyond_noise", beyond_noise()},
          {"rule", "per observable z = (simulated - measured) / sqrt(seed var / K + measured var / n + g^T C g); per group: the curve "
                   "chi2 = r^T (I + A C A^T)^-1 r of the level residuals whitened by the objective's pooled covariance (L dof), Bg z^2 "
                   "(1 dof), the sieves the sum of z^2 over the classes where anything moved; Holm across the groups, beyond the noise "
                   "when the adjusted p < 0.05"},
          {"groups", group_rows},
          {"observables", rows}};
}

MisfitSignature misfit_signature(const Experiment& experiment, const ObjectiveSpec& objective, const std::vector<RunResult>& base,
                                 const std::vector<ParameterShift>& shifts, const Eigen::MatrixXd& covariance,
                                 const std::vector<RunResult>* noise_from) {
  const std::vector<RunResult>& scatter_runs = noise_from ? *noise_from : base;
  if (base.empty() || scatter_runs.empty()) throw std::invalid_argument(experiment.id + ": no simulated runs to compare with");
  if (covariance.rows() != static_cast<Eigen::Index>(shifts.size()) || covariance.cols() != covariance.rows())
    throw std::invalid_argument(experiment.id + ": " + std::to_string(shifts.size()) + " parameter shifts for a covariance of " +
                                std::to_string(covariance.rows()) + " x " + std::to_string(covariance.cols()));
  ObjectiveSpec spec = objective;
  spec.use_curve = true;
  spec.use_bg = false;
  spec.use_sieves = false;
  for (const Repetition& r : experiment.repetitions) {
    if (r.bg_percent) spec.use_bg = true;
    if (!measured_sieve_change_percent(r).empty()) spec.use_sieves = true;
  }
  const MeasuredTargets t = measured_targets(experiment, spec, base.size());
  const bool seed_scatter_known = scatter_runs.size() > 1;

  MisfitSignature out;
  out.experiment = experiment.id;
  // One observable: its value per run, the measured mean and floored sd over n repetitions.
  auto add = [&](const std::string& name, const std::string& unit, const std::function<double(const RunResult&)>& value, double measured_mean,
                 double measured_sd, std::size_t n) {
    std::vector<double> sim, scatter;
    for (const RunResult& r : base) sim.push_back(value(r));
    for (const RunResult& r : scatter_runs) scatter.push_back(value(r));
    const double mean = gsl_stats_mean(sim.data(), 1, sim.size());
    Eigen::VectorXd g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(shifts.size()));
    for (std::size_t i = 0; i < shifts.size(); ++i) {
      std::vector<double> moved, behind;
      for (const RunResult& r : shifts[i].runs) moved.push_back(value(r));
      for (const RunResult& r : shifts[i].behind) behind.push_back(value(r));
      const double from = behind.empty() ? mean : gsl_stats_mean(behind.data(), 1, behind.size());
      g(static_cast<Eigen::Index>(i)) = (gsl_stats_mean(moved.data(), 1, moved.size()) - from) / shifts[i].step;
    }
    // One seed has no scatter of its own: a specimen of the model then scatters as the measured ones do.
    const double seed_sd = seed_scatter_known ? gsl_stats_sd(scatter.data(), 1, scatter.size()) : measured_sd;
    ObservableMisfit o;
    o.name = name;
    o.unit = unit;
    o.test = {mean, measured_mean, seed_sd / std::sqrt(double(sim.size())), measured_sd / std::sqrt(double(std::max<std::size_t>(1, n))),
              std::sqrt(std::max(0.0, double(g.transpose() * covariance * g)))};
    const double z = o.test.z();
    o.p_value = std::isfinite(z) ? std::erfc(std::abs(z) / std::sqrt(2.0)) : 0.0;
    out.observables.push_back(o);
  };
  for (std::size_t l = 0; l < t.levels_N.size(); ++l) {
    const double level = t.levels_N[l];
    add("u at " + number_text(std::round(units::N_to_kN(level) * 100) / 100) + " kN", "mm",
        [level](const RunResult& r) { return units::m_to_mm(simulated_compression_at(r, level)); }, units::m_to_mm(t.compression_mean_m[l]),
        units::m_to_mm(t.compression_sd_m[l]), t.curve_repetitions);
  }
  if (spec.use_bg) add("Bg", "%", [](const RunResult& r) { return r.bg_percent; }, t.bg_mean_percent, t.bg_sd_percent, t.bg_repetitions);
  for (std::size_t i = 0; i < t.sieve_classes.size(); ++i) {
    const std::size_t c = t.sieve_classes[i];
    add(sieve_class_name(t.sieves_mm, c), "points", [c](const RunResult& r) { return simulated_sieve_change_percent(r).at(c); },
        t.sieve_change_mean_percent[i], t.sieve_sd_percent[i], t.sieve_repetitions);
  }
  // The curve as one: its level residuals whitened as the objective whitens them.
  MeasuredTargets pooled = t;
  pool_with_seed_scatter(pooled, spec, scatter_runs);
  const std::size_t L = t.levels_N.size();
  auto whitened_levels = [&](const std::vector<RunResult>& runs) {
    const Residuals r = residuals(pooled, spec, runs);
    return Eigen::Map<const Eigen::VectorXd>(r.values.data(), static_cast<Eigen::Index>(L)).eval();
  };
  const Eigen::VectorXd r = whitened_levels(base);
  Eigen::MatrixXd A(static_cast<Eigen::Index>(L), static_cast<Eigen::Index>(shifts.size()));
  for (std::size_t i = 0; i < shifts.size(); ++i)
    A.col(static_cast<Eigen::Index>(i)) =
        (whitened_levels(shifts[i].runs) - (shifts[i].behind.empty() ? r : whitened_levels(shifts[i].behind))) / shifts[i].step;
  const Eigen::MatrixXd noise = Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(L), static_cast<Eigen::Index>(L)) + A * covariance * A.transpose();
  GroupTest curve{"the curve", double(r.transpose() * noise.ldlt().solve(r)), static_cast<int>(L)};
  curve.p_value = gsl_cdf_chisq_Q(curve.statistic, double(curve.dof));
  out.groups.push_back(curve);
  GroupTest bg{"Bg"}, sieves{"the sieves"};
  // A class nothing moved in or out of says nothing (says_nothing). The changes of the classes sum to zero (the mass is conserved), so one class repeats the others:
  // the coarsest that moved is left out. What is left of two classes is Bg again (equal spheres
  // break into the next class only), so the sieves are a test of their own from three on.
  std::vector<const ObservableMisfit*> moved;
  for (const ObservableMisfit& o : out.observables) {
    if (o.name == "Bg") bg.statistic = o.test.z() * o.test.z(), bg.dof = 1;
    if (o.unit == "points" && !o.says_nothing()) moved.push_back(&o);
  }
  if (moved.size() >= 3)
    for (std::size_t i = 0; i + 1 < moved.size(); ++i)  // classes pan first: the last moved is the coarsest
      sieves.statistic += moved[i]->test.z() * moved[i]->test.z(), sieves.dof += 1;
  for (GroupTest* g : {&bg, &sieves})
    if (g->dof > 0) {
      g->p_value = gsl_cdf_chisq_Q(g->statistic, double(g->dof));
      out.groups.push_back(*g);
    }
  std::vector<double> p;
  for (const GroupTest& g : out.groups) p.push_back(g.p_value);
  const std::vector<double> adjusted = holm_adjusted(p);
  for (std::size_t i = 0; i < out.groups.size(); ++i) out.groups[i].p_holm = adjusted[i];
  return out;
}

}  // namespace ugm
