#include "calib/paper_findings.hpp"

#include "calib/objective.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <gsl/gsl_fit.h>
#include <gsl/gsl_statistics_double.h>

#include "core/fragment_model.hpp"
#include "core/model_registry.hpp"
#include "io/packing_store.hpp"
#include "core/sieve_analysis.hpp"
#include "core/units.hpp"

namespace ugm {

namespace {
constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

SieveSet sieves_of(const Experiment& experiment) {
  std::vector<double> openings_m;
  for (double s : experiment.sieves_mm) openings_m.push_back(units::mm_to_m(s));
  return SieveSet(openings_m);
}

}  // namespace

double largest_load_drop_kN(const CompressionOutcome& test) {
  double drop = 0.0;
  for (std::size_t k = 1; k < test.curve.size(); ++k) {
    if (test.curve[k].unloading) break;
    drop = std::max(drop, test.curve[k - 1].force_N - test.curve[k].force_N);
  }
  return units::N_to_kN(drop);
}

double loading_curve_exponent(const CompressionOutcome& test, double lo_fraction, double hi_fraction) {
  std::vector<double> log_u, log_p;
  for (const CurvePoint& p : test.curve) {
    if (p.unloading) break;
    if (p.compression_m <= 0.0 || p.force_N < lo_fraction * test.peak_force_N || p.force_N > hi_fraction * test.peak_force_N) continue;
    log_u.push_back(std::log(p.compression_m));
    log_p.push_back(std::log(p.force_N));
  }
  if (log_u.size() < 3) return not_a_number;
  double intercept, slope, c00, c01, c11, sumsq;
  gsl_fit_linear(log_u.data(), 1, log_p.data(), 1, log_u.size(), &intercept, &slope, &c00, &c01, &c11, &sumsq);
  return slope;
}

double inertial_number_at_first_fracture(const RunResult& run) {
  if (run.fractures.empty()) return not_a_number;
  double first = run.fractures.front().time_s;
  for (const FractureRecord& f : run.fractures) first = std::min(first, f.time_s);
  for (const CurvePoint& p : run.compression.curve)
    if (p.time_s >= first) return p.inertial_number;
  return not_a_number;
}

Packing packing_of_run(const Experiment& experiment, const RunResult& run, const std::filesystem::path& cache_dir) {
  return obtain_packing(specimen_for(experiment, run.parameters, run.options.packing_seed, run.options.preparation), cache_dir).packing;
}

std::vector<BreakagePoint> breakage_history(const Experiment& experiment, const RunResult& run, const Packing& packing) {
  if (packing.radius_m.size() != run.n_particles)
    throw std::invalid_argument("breakage history of " + run.experiment_id + ": the packing has " + std::to_string(packing.radius_m.size()) +
                                " particles, the run " + std::to_string(run.n_particles));
  // The load at a fracture: the largest force recorded up to its time (the head force while
  // loading; the peak once unloading has begun).
  std::vector<double> running_max_N;
  double highest = 0.0;
  for (const CurvePoint& p : run.compression.curve) running_max_N.push_back(highest = std::max(highest, p.force_N));
  auto load_at = [&](double time_s) {
    std::size_t k = 0;
    while (k + 1 < run.compression.curve.size() && run.compression.curve[k + 1].time_s <= time_s) ++k;
    return run.compression.curve.empty() ? 0.0 : running_max_N[k];
  };
  std::map<std::uint32_t, double> first_fracture_time;
  for (const FractureRecord& f : run.fractures) {
    auto [it, inserted] = first_fracture_time.emplace(f.particle, f.time_s);
    if (!inserted) it->second = std::min(it->second, f.time_s);
  }
  std::vector<std::pair<double, std::uint32_t>> by_load;
  for (const auto& [particle, time_s] : first_fracture_time) by_load.emplace_back(load_at(time_s), particle);
  std::sort(by_load.begin(), by_load.end());

  const SieveSet sieves = sieves_of(experiment);
  const auto fragments =
      builtin_model_registry().make_fragment_model(run.parameters.fragments, run.parameters.values_of(ModelRole::fragments));
  std::vector<double> diameters;
  for (double r : packing.radius_m) diameters.push_back(2.0 * r);
  const std::vector<double> before = sieve_spheres(sieves, diameters).retained_percent();
  std::vector<bool> fractured(diameters.size(), false);
  std::vector<BreakagePoint> history{{0.0, 0.0}};
  for (std::size_t k = 0; k < by_load.size(); ++k) {
    fractured.at(by_load[k].second) = true;
    if (k + 1 < by_load.size() && by_load[k + 1].first == by_load[k].first) continue;  // one point per load
    const auto after = sieve_after_fracture(sieves, diameters, fractured, *fragments).retained_percent();
    history.push_back({units::N_to_kN(by_load[k].first), breakage_index_percent(before, after)});
  }
  return history;
}

double bg_at_load(const std::vector<BreakagePoint>& history, double force_kN) {
  double bg = 0.0;
  for (const BreakagePoint& p : history)
    if (p.force_kN <= force_kN) bg = p.bg_percent;
  return bg;
}

FractureDistribution fracture_distribution(const Experiment& experiment, const std::vector<RunResult>& runs,
                                           const std::vector<Packing>& packings) {
  if (runs.size() != packings.size()) throw std::invalid_argument("fracture distribution: one packing per run expected");
  const SieveSet sieves = sieves_of(experiment);
  FractureDistribution d;
  d.height_share_percent.assign(10, 0.0);
  d.fractured_volume_share_percent.assign(sieves.class_count(), 0.0);
  d.specimen_volume_share_percent.assign(sieves.class_count(), 0.0);
  d.class_lower_mm.push_back(0.0);
  for (double s : experiment.sieves_mm) d.class_lower_mm.push_back(s);
  double upper = 0.0, fractured_volume = 0.0, specimen_volume = 0.0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    for (double radius : packings[r].radius_m) {
      const double v = std::pow(radius, 3);
      d.specimen_volume_share_percent[sieves.size_class(2.0 * radius)] += v;
      specimen_volume += v;
    }
    std::map<std::uint32_t, const FractureRecord*> first;  // a particle counts once, where it first broke
    for (const FractureRecord& f : runs[r].fractures)
      if (!first.count(f.particle) || f.time_s < first[f.particle]->time_s) first[f.particle] = &f;
    for (const auto& [particle, f] : first) {
      const double height_m = packings[r].top_m - units::mm_to_m(std::max(0.0, f->compression_mm));
      const double relative = std::clamp(units::mm_to_m(f->z_mm) / height_m, 0.0, 0.999999);
      d.height_share_percent[static_cast<std::size_t>(10.0 * relative)] += 1.0;
      upper += relative >= 0.5;
      const double v = std::pow(f->diameter_mm, 3);
      d.fractured_volume_share_percent[sieves.size_class(units::mm_to_m(f->diameter_mm))] += v;
      fractured_volume += v;
      ++d.fractured;
    }
  }
  for (double& h : d.height_share_percent) h = d.fractured ? 100.0 * h / d.fractured : 0.0;
  for (double& v : d.fractured_volume_share_percent) v = fractured_volume > 0 ? 100.0 * v / fractured_volume : 0.0;
  for (double& v : d.specimen_volume_share_percent) v = specimen_volume > 0 ? 100.0 * v / specimen_volume : 0.0;
  d.upper_half_percent = d.fractured ? 100.0 * upper / d.fractured : not_a_number;
  return d;
}

double initial_secant_stiffness(const CompressionOutcome& test, double force_N) {
  return force_N / first_crossing(test, force_N).value_or(not_a_number);
}

double upper_secant_stiffness(const CompressionOutcome& test, double from_force_N) {
  const double u_from = first_crossing(test, from_force_N).value_or(not_a_number);
  const double u_peak = test.compression_at_peak_m;
  if (!(u_peak > u_from)) return not_a_number;
  return (test.peak_force_N - from_force_N) / (u_peak - u_from);
}

namespace {
// Elasticity of the seed mean of `output` between the low and high runs, paired by seed.
Elasticity elasticity(const std::vector<RunResult>& low, const std::vector<RunResult>& high, double log_step,
                      double (*output)(const RunResult&, double), double argument) {
  std::vector<double> lo, hi, diff;
  for (std::size_t k = 0; k < low.size(); ++k) {
    const double a = output(low[k], argument), b = output(high[k], argument);
    if (!std::isfinite(a) || !std::isfinite(b)) continue;
    lo.push_back(a), hi.push_back(b), diff.push_back(b - a);
  }
  if (lo.size() < 2) return {not_a_number, not_a_number};
  const double mean = 0.5 * (gsl_stats_mean(lo.data(), 1, lo.size()) + gsl_stats_mean(hi.data(), 1, hi.size()));
  const double mean_diff = gsl_stats_mean(diff.data(), 1, diff.size());
  const double se_diff = gsl_stats_sd(diff.data(), 1, diff.size()) / std::sqrt(double(diff.size()));
  if (mean == 0.0) return {0.0, not_a_number};
  return {mean_diff / (mean * log_step), se_diff / (std::abs(mean) * log_step)};
}
double initial_output(const RunResult& r, double force_N) { return initial_secant_stiffness(r.compression, force_N); }
double upper_output(const RunResult& r, double force_N) { return upper_secant_stiffness(r.compression, force_N); }
double bg_output(const RunResult& r, double) { return r.bg_percent; }
}  // namespace

SensitivityStudy parameter_sensitivity(const RunPlace& database, const Experiment& experiment, const ModelParameters& parameters,
                                       const std::vector<std::string>& names, double relative_step, double initial_force_kN,
                                       const FitSpec& seeds_and_run) {
  if (!(relative_step > 0.0 && relative_step < 1.0))
    throw std::invalid_argument("sensitivity: relative step " + std::to_string(relative_step) + " must lie in (0, 1)");
  if (seeds_and_run.seeds < 2) throw std::invalid_argument("sensitivity: at least 2 seeds are needed for a standard error");
  SensitivityStudy study;
  study.initial_force_kN = initial_force_kN;
  const double force_N = units::kN_to_N(initial_force_kN);
  const double log_step = std::log1p(relative_step) - std::log1p(-relative_step);
  for (const std::string& name : names) {
    ParameterSensitivity s;
    s.parameter = name;
    ModelParameters low = parameters, high = parameters;
    s.low = parameters.value(name) * (1.0 - relative_step);
    s.high = parameters.value(name) * (1.0 + relative_step);
    low.set(name, s.low);
    high.set(name, s.high);
    const SeedRuns a = simulate_seeds(database, experiment, low, seeds_and_run);
    const SeedRuns b = simulate_seeds(database, experiment, high, seeds_and_run);
    study.simulated += a.simulated + b.simulated;
    study.reused += a.reused + b.reused;
    s.initial_stiffness = elasticity(a.runs, b.runs, log_step, initial_output, force_N);
    s.upper_stiffness = elasticity(a.runs, b.runs, log_step, upper_output, force_N);
    s.bg = elasticity(a.runs, b.runs, log_step, bg_output, 0.0);
    study.parameters.push_back(s);
  }
  return study;
}

std::string paper_values_verdict(const std::vector<ParameterAgainstPaper>& parameters) {
  std::string excluded, unmeasured;
  for (const auto& p : parameters) {
    if (!p.ci95) unmeasured += (unmeasured.empty() ? "" : ", ") + p.name;
    else if (!(p.ci95->first <= p.paper_value && p.paper_value <= p.ci95->second)) excluded += (excluded.empty() ? "" : ", ") + p.name;
  }
  if (!excluded.empty()) return "no (the interval of " + excluded + " excludes the paper's value)";
  if (!unmeasured.empty()) return "not shown (" + unmeasured + " not identifiable, no interval; the others' intervals hold the paper's values)";
  return "yes (each interval holds the paper's value)";
}

}  // namespace ugm
