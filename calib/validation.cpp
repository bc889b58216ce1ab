#include "calib/validation.hpp"

#include "calib/fit_file.hpp"
#include "calib/run_database.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "calib/instrument_reading.hpp"
#include "calib/measured_band.hpp"
#include "calib/objective.hpp"
#include "core/number_text.hpp"
#include "core/units.hpp"

namespace ugm {

namespace {

struct Stats {
  double mean = 0.0, sd = 0.0, min = 0.0, max = 0.0;
  std::size_t n = 0;
};

// Mean, sample sd, min and max: bg_spread's, for any quantity.
Stats stats_of(const std::vector<double>& v) {
  const BgSpread b = bg_spread(v);
  return {b.mean_percent, b.stddev_percent, b.min_percent, b.max_percent, b.count};
}

// The simulated loading branch as (compression, force), up to the first unloading point.
void loading_path(const RunResult& r, std::vector<double>& u, std::vector<double>& f) {
  u.clear(), f.clear();
  for (const CurvePoint& p : r.compression.curve) {
    if (p.unloading) break;
    u.push_back(p.compression_m), f.push_back(p.force_N);
  }
}

struct Metrics {
  double bg_percent = 0.0, compression_at_peak_mm = 0.0;
};

Metrics mean_metrics(const std::vector<RunResult>& runs) {
  Metrics m;
  for (const RunResult& r : runs) m.bg_percent += r.bg_percent, m.compression_at_peak_mm += units::m_to_mm(r.compression.compression_at_peak_m);
  m.bg_percent /= double(runs.size()), m.compression_at_peak_mm /= double(runs.size());
  return m;
}

}  // namespace

void ValidationSpec::validate() const {
  if (seeds < 1) throw std::invalid_argument("--seeds " + std::to_string(seeds) + ": expected K >= 1 seed pairs per experiment");
}

double MisfitTest::z() const {
  const double var = seed_sd_of_mean * seed_sd_of_mean + measured_sd_of_mean * measured_sd_of_mean + parameter_sd * parameter_sd;
  return var > 0.0 ? (simulated - measured) / std::sqrt(var) : (simulated == measured ? 0.0 : HUGE_VAL);
}

nlohmann::ordered_json MisfitTest::to_json() const {
  const double zz = z();
  return {{"simulated", simulated},
          {"measured", measured},
          {"seed_sd_of_mean", seed_sd_of_mean},
          {"measured_sd_of_mean", measured_sd_of_mean},
          {"parameter_sd", parameter_sd},
          {"z", std::isfinite(zz) ? nlohmann::ordered_json(zz) : nlohmann::ordered_json(nullptr)},
          {"explained", explained()}};
}

CurveComparison compare_curves(const Experiment& experiment, const std::vector<RunResult>& seeds) {
  const MeasuredBand band = measured_band(experiment);
  std::size_t all = 0;
  for (const BandPoint& p : band.points) all = std::max(all, p.count);
  std::vector<std::vector<double>> u(seeds.size()), f(seeds.size());
  for (std::size_t k = 0; k < seeds.size(); ++k) loading_path(seeds[k], u[k], f[k]);
  CurveComparison c;
  double sum_sq = 0.0, sum = 0.0;
  std::size_t inside = 0;
  for (const BandPoint& p : band.points) {
    if (p.count < all || p.compression_m <= 0.0) continue;  // where every repetition still is
    double mean = 0.0;
    bool everyone = true;
    for (std::size_t k = 0; k < seeds.size() && everyone; ++k) {
      const auto v = value_at_first_reach(u[k], f[k], p.compression_m);
      if (v) mean += *v;
      else everyone = false;
    }
    if (!everyone) continue;  // the simulated mean ends where its first seed reached Pmax
    mean /= double(seeds.size());
    const double e = 100.0 * (mean - p.mean_force_N) / p.mean_force_N;
    sum_sq += e * e, sum += e, ++c.points;
    if (std::abs(e) > std::abs(c.error_max_percent) || c.points == 1)
      c.error_max_percent = e, c.error_max_at_mm = units::m_to_mm(p.compression_m), c.error_max_at_force_kN = units::N_to_kN(p.mean_force_N);
    inside += mean >= p.min_force_N && mean <= p.max_force_N;
    c.compared_up_to_mm = units::m_to_mm(p.compression_m);
    c.compression_mm.push_back(units::m_to_mm(p.compression_m));
    c.simulated_mean_kN.push_back(units::N_to_kN(mean));
    c.measured_mean_kN.push_back(units::N_to_kN(p.mean_force_N));
    c.measured_min_kN.push_back(units::N_to_kN(p.min_force_N));
    c.measured_max_kN.push_back(units::N_to_kN(p.max_force_N));
  }
  if (c.points > 0) {
    c.error_rms_percent = std::sqrt(sum_sq / double(c.points));
    c.error_mean_signed_percent = sum / double(c.points);
    c.inside_band_percent = 100.0 * double(inside) / double(c.points);
  }
  return c;
}

ExperimentValidation validate_experiment(const RunPlace& database, const Experiment& recorded,
                                         const ModelParameters& parameters, const ParameterUncertainty& uncertainty,
                                         const ValidationSpec& spec, const std::function<void(const std::string&)>& progress) {
  spec.validate();
  const Experiment experiment = as_read_by(recorded, parameters);
  if (!experiment.has_measurements())
    throw std::invalid_argument(experiment.id + ": no repetitions, so nothing to validate against (" + experiment.definition_file.string() + ")");
  std::vector<double> meas_bg, meas_peak;
  for (const Repetition& r : experiment.repetitions) {
    if (r.bg_percent) meas_bg.push_back(*r.bg_percent);
    if (r.has_curve()) meas_peak.push_back(units::m_to_mm(r.compression_at_peak_m()));
  }
  if (meas_peak.empty()) throw std::invalid_argument(experiment.id + ": no measured curve to validate against");
  const auto start = std::chrono::steady_clock::now();
  const std::vector<SeedPair> pairs = fit_seed_pairs(spec.seeds);

  ExperimentValidation out;
  if (progress) progress(experiment.id + ": " + std::to_string(spec.seeds) + " seeds at the fitted parameters");
  SeedRuns base = simulate_seed_pairs(database, experiment, parameters, pairs, spec.run, spec.parallel_seeds, progress);
  out.simulated += base.simulated, out.reused += base.reused;
  std::vector<std::int64_t> run_ids = base.run_ids;
  const Metrics at = mean_metrics(base.runs);

  // Forward differences at +1 standard error (common random numbers: the same seeds), through
  // the covariance: var = g^T C g.
  Eigen::VectorXd g_bg = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(uncertainty.names.size()));
  Eigen::VectorXd g_peak = g_bg;
  nlohmann::ordered_json sensitivities = nlohmann::ordered_json::array();
  if (spec.propagate)
    for (std::size_t i = 0; i < uncertainty.names.size(); ++i) {
      ModelParameters shifted = parameters;
      const double step = uncertainty.stderrs[i];
      const std::string& name = uncertainty.names[i];
      shifted.set(name, parameters.value(name) + step);
      try {
        shifted.validate();
      } catch (const std::invalid_argument&) {
        shifted.set(name, shifted.value(name) - 2 * step);  // e.g. Cw + se beyond 1: step down instead
      }
      const double h = shifted.value(name) - parameters.value(name);
      if (progress) progress(experiment.id + ": " + name + " moved by " + number_text(h) + " (one standard error: propagating its uncertainty)");
      SeedRuns moved = simulate_seed_pairs(database, experiment, shifted, pairs, spec.run, spec.parallel_seeds, progress);
      out.simulated += moved.simulated, out.reused += moved.reused;
      run_ids.insert(run_ids.end(), moved.run_ids.begin(), moved.run_ids.end());
      const Metrics m = mean_metrics(moved.runs);
      g_bg(static_cast<Eigen::Index>(i)) = (m.bg_percent - at.bg_percent) / h;
      g_peak(static_cast<Eigen::Index>(i)) = (m.compression_at_peak_mm - at.compression_at_peak_mm) / h;
      sensitivities.push_back({{"parameter", uncertainty.names[i]}, {"step", h},
                               {"d_bg_percent", g_bg(static_cast<Eigen::Index>(i))},
                               {"d_compression_at_pmax_mm", g_peak(static_cast<Eigen::Index>(i))}});
    }

  std::vector<double> sim_bg, sim_peak;
  for (const RunResult& r : base.runs) sim_bg.push_back(r.bg_percent), sim_peak.push_back(units::m_to_mm(r.compression.compression_at_peak_m));
  const Stats sb = stats_of(sim_bg), sp = stats_of(sim_peak), mb = stats_of(meas_bg), mp = stats_of(meas_peak);
  // One seed has no scatter of its own: a specimen of the model then scatters as the measured ones
  // do (what a right model would give), so the verdict does not pretend a single run is exact.
  const bool seed_scatter_known = spec.seeds > 1;
  const double bg_seed_sd = seed_scatter_known ? sb.sd : mb.sd, peak_seed_sd = seed_scatter_known ? sp.sd : mp.sd;
  MisfitTest bg{sb.mean, mb.mean, bg_seed_sd / std::sqrt(double(sb.n)), mb.n ? mb.sd / std::sqrt(double(mb.n)) : 0.0,
                std::sqrt(std::max(0.0, double(g_bg.transpose() * uncertainty.covariance * g_bg)))};
  MisfitTest peak{sp.mean, mp.mean, peak_seed_sd / std::sqrt(double(sp.n)), mp.sd / std::sqrt(double(mp.n)),
                  std::sqrt(std::max(0.0, double(g_peak.transpose() * uncertainty.covariance * g_peak)))};
  // The sieves, class by class (the fit's parameter uncertainty is not propagated to them).
  nlohmann::ordered_json sieves = nlohmann::ordered_json::array();
  std::vector<std::vector<double>> measured_changes;
  for (const Repetition& r : experiment.repetitions)
    if (auto c = measured_sieve_change_percent(r); !c.empty()) measured_changes.push_back(std::move(c));
  if (!measured_changes.empty())
    for (std::size_t c = 0; c <= coarsest_sieve_class(experiment); ++c) {
      std::vector<double> sim, meas;
      for (const RunResult& r : base.runs) sim.push_back(simulated_sieve_change_percent(r).at(c));
      for (const auto& m : measured_changes) meas.push_back(m.at(c));
      const Stats s = stats_of(sim), m = stats_of(meas);
      // The balance resolves a class to a few hundredths of a point, and untouched classes have no
      // scatter at all: the measured sd is floored as the objective floors it.
      const ObjectiveSpec floors;
      const double measured_sd = std::max({m.sd, floors.sieve_floor_percent, floors.sieve_floor_relative * std::abs(m.mean)});
      const MisfitTest test{s.mean, m.mean, (seed_scatter_known ? s.sd : measured_sd) / std::sqrt(double(s.n)),
                            measured_sd / std::sqrt(double(std::max<std::size_t>(1, m.n))), 0.0};
      nlohmann::ordered_json row = test.to_json();
      row["class"] = sieve_class_name(experiment.sieves_mm, c);
      sieves.push_back(row);
    }
  out.curve = compare_curves(experiment, base.runs);
  out.runs = std::move(base.runs);

  nlohmann::ordered_json j;
  j["id"] = experiment.id;
  j["seeds"] = spec.seeds;
  j["curve_error_max_percent"] = out.curve.error_max_percent;
  j["curve_error_max_at_mm"] = out.curve.error_max_at_mm;
  j["curve_error_max_at_force_kN"] = out.curve.error_max_at_force_kN;
  j["curve_error_rms_percent"] = out.curve.error_rms_percent;
  j["curve_error_mean_signed_percent"] = out.curve.error_mean_signed_percent;
  j["inside_band_percent"] = out.curve.inside_band_percent;
  j["curve_compared_up_to_mm"] = out.curve.compared_up_to_mm;
  j["curve_points"] = out.curve.points;
  j["bg_sim_mean_percent"] = sb.mean;
  j["bg_sim_min_percent"] = sb.min;
  j["bg_sim_max_percent"] = sb.max;
  j["bg_sim_sd_percent"] = sb.sd;
  j["bg_meas_mean_percent"] = mb.mean;
  j["bg_meas_min_percent"] = mb.min;
  j["bg_meas_max_percent"] = mb.max;
  j["bg_meas_sd_percent"] = mb.sd;
  j["compression_at_pmax_sim_mean_mm"] = sp.mean;
  j["compression_at_pmax_sim_min_mm"] = sp.min;
  j["compression_at_pmax_sim_max_mm"] = sp.max;
  j["compression_at_pmax_meas_mean_mm"] = mp.mean;
  j["compression_at_pmax_meas_min_mm"] = mp.min;
  j["compression_at_pmax_meas_max_mm"] = mp.max;
  j["misfit"] = {{"bg_percent", bg.to_json()}, {"compression_at_pmax_mm", peak.to_json()},
                 {"seed_scatter", seed_scatter_known ? "from the K seeds" : "K = 1: taken as the measured repetitions' scatter"},
                 {"rule", "explained when |simulated - measured| <= 2 sqrt(seed var / K + measured var / n + g^T C g), g the forward "
                          "differences at +1 se of each propagated parameter, C their covariance from the fit file"},
                 {"propagated", spec.propagate ? nlohmann::ordered_json(uncertainty.names) : nlohmann::ordered_json::array()},
                 {"not_propagated", spec.propagate ? nlohmann::ordered_json(uncertainty.not_propagated)
                                                   : nlohmann::ordered_json("all (--no-propagate)")},
                 {"sensitivities", sensitivities},
                 {"sieves", sieves},
                 {"sieves_rule", "per size class, the change of its retained share (after - before, percent): the same test, the "
                                 "measured sd floored at 0.3 points or 10 % (as the objective), without the parameters' uncertainty"}};
  j["runs_simulated"] = out.simulated;
  j["runs_reused"] = out.reused;
  j["run_ids"] = run_ids;  // ids of `database`; the keys find the same runs in any database
  j["run_keys"] = RunDatabase(database.file).simulation_keys(run_ids);
  j["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.json = j;
  return out;
}

}  // namespace ugm
