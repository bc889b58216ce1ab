#include "calib/seed_scatter.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <numeric>
#include <stdexcept>

#include <gsl/gsl_statistics_double.h>

#include "calib/curve_scatter.hpp"
#include "calib/instrument_reading.hpp"
#include "calib/measured_band.hpp"
#include "core/packing_descriptors.hpp"
#include "io/packing_store.hpp"
#include "core/number_text.hpp"
#include "core/units.hpp"

namespace ugm {

namespace {

nlohmann::ordered_json spread_json(const std::vector<double>& v) {
  if (v.empty()) return nullptr;
  const BgSpread b = bg_spread(v);  // mean, sample sd, min, max of any quantity
  return {{"mean", b.mean_percent}, {"sd", b.stddev_percent}, {"min", b.min_percent}, {"max", b.max_percent},
          {"range", b.max_percent - b.min_percent}, {"count", b.count}};
}

LoadingCurve loading_curve(const RunResult& run) {
  LoadingCurve c;
  for (const CurvePoint& p : run.compression.curve) {
    if (p.unloading) break;
    c.compression_m.push_back(p.compression_m), c.force_N.push_back(p.force_N);
  }
  return c;
}

nlohmann::ordered_json deviation_json(const std::vector<LoadingCurve>& curves, double pmax_N) {
  const auto d = deviation_over_triples(curves, pmax_N);
  if (!d) return nullptr;
  return {{"median_percent", 100.0 * d->median}, {"min_percent", 100.0 * d->min}, {"max_percent", 100.0 * d->max}, {"triples", d->triples}};
}

nlohmann::ordered_json correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const std::optional<double> r = correlation_over_seeds(a, b);
  return r ? nlohmann::ordered_json(*r) : nlohmann::ordered_json(nullptr);
}

// Per seed, how its specimen was prepared and what it did, and how each descriptor goes with the
// compression at Pmax and with Bg over the seeds.
nlohmann::ordered_json preparation_anatomy(const Experiment& experiment, const std::vector<RunResult>& runs, const RunOptions& options) {
  nlohmann::ordered_json seeds = nlohmann::ordered_json::array();
  std::map<std::string, std::vector<double>> descriptor;
  std::vector<double> compression, bg;
  const char* names[] = {"porosity_to_surface", "porosity_at_preload", "top_protrusion_mm", "coordination_number",
                         "handover_rms_speed_mm_per_s", "deposition_friction", "head_contacts_at_preload", "fractures_below_20pct_pmax"};
  for (const RunResult& r : runs) {
    const Packing packing =
        obtain_packing(specimen_for(experiment, r.parameters, r.options.packing_seed, r.options.preparation), options.cache_dir).packing;
    const PackingDescriptors d = describe_packing(packing);
    // Fractures before the load reaches 20 % of Pmax: the early load drops near the head.
    int early = 0;
    for (const CurvePoint& c : r.compression.curve) {
      if (c.unloading || c.force_N >= deviation_from_force_fraction * units::kN_to_N(experiment.pmax_kN)) break;
      early = c.fractured;
    }
    const int contacts = r.compression.head_contacts_at_preload;
    const double values[] = {r.porosity, r.porosity_at_preload, units::m_to_mm(d.top_protrusion_m), d.coordination_number,
                             units::m_to_mm(packing.handover_rms_speed_m_per_s), r.deposition_friction,
                             contacts >= 0 ? double(contacts) : NAN, double(early)};
    nlohmann::ordered_json row = {{"packing_seed", r.options.packing_seed}, {"strength_seed", r.options.strength_seed}};
    for (std::size_t k = 0; k < std::size(names); ++k) {
      row[names[k]] = std::isfinite(values[k]) ? nlohmann::ordered_json(values[k]) : nlohmann::ordered_json(nullptr);
      descriptor[names[k]].push_back(values[k]);
    }
    row["compression_at_pmax_mm"] = units::m_to_mm(r.compression.compression_at_peak_m);
    row["bg_percent"] = r.bg_percent;
    compression.push_back(units::m_to_mm(r.compression.compression_at_peak_m)), bg.push_back(r.bg_percent);
    seeds.push_back(row);
  }
  nlohmann::ordered_json correlations = nlohmann::ordered_json::object();
  for (const char* name : names) {
    const std::vector<double>& v = descriptor[name];
    const bool known = std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    correlations[name] = {{"with_compression_at_pmax", known ? correlation(v, compression) : nlohmann::ordered_json(nullptr)},
                          {"with_bg", known ? correlation(v, bg) : nlohmann::ordered_json(nullptr)}};
  }
  return {{"seeds", seeds}, {"correlations", correlations}};
}

std::vector<double> loading_force_at(const std::vector<RunResult>& runs, double compression_m) {
  std::vector<double> out;
  for (const RunResult& r : runs) {
    std::vector<double> u, f;
    for (const CurvePoint& p : r.compression.curve) {
      if (p.unloading) break;
      u.push_back(p.compression_m), f.push_back(p.force_N);
    }
    if (const auto v = value_at_first_reach(u, f, compression_m)) out.push_back(units::N_to_kN(*v));
  }
  return out;
}

}  // namespace

void ScatterSpec::validate() const {
  if (seeds < 2) throw std::invalid_argument("--seeds " + std::to_string(seeds) + ": a scatter needs at least 2 seeds");
  if (first_seed < 1) throw std::invalid_argument("--first-seed 0: seeds start at 1");
  if (vary != "strength" && vary != "packing" && vary != "both")
    throw std::invalid_argument("--vary '" + vary + "': expected strength, packing or both");
  for (double m : m_values)
    if (!(m > 0.0 && std::isfinite(m))) throw std::invalid_argument("--m " + number_text(m) + ": expected a Weibull modulus > 0");
}

std::optional<double> correlation_over_seeds(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = a.size();
  if (n < 3 || b.size() != n) return std::nullopt;
  auto varies = [n](const std::vector<double>& v) {
    const double mean = gsl_stats_mean(v.data(), 1, n);
    const double sd = gsl_stats_sd_m(v.data(), 1, n, mean);
    return std::isfinite(sd) && sd > 0.0 && sd > 1e-9 * std::abs(mean);
  };
  if (!varies(a) || !varies(b)) return std::nullopt;
  const double r = gsl_stats_correlation(a.data(), 1, b.data(), 1, n);
  if (!std::isfinite(r)) return std::nullopt;
  return std::clamp(r, -1.0, 1.0);  // rounding may step just outside
}

std::vector<SeedPair> scatter_seed_pairs(const std::string& vary, int seeds, std::uint64_t first_seed) {
  std::vector<SeedPair> pairs;
  for (int k = 0; k < seeds; ++k) {
    const std::uint64_t s = first_seed + static_cast<std::uint64_t>(k);
    pairs.push_back(vary == "strength"  ? SeedPair{first_seed, s}
                    : vary == "packing" ? SeedPair{s, first_seed}
                                        : SeedPair{s, s});
  }
  return pairs;
}

ScatterStudy seed_scatter_study(const RunPlace& database, const Experiment& recorded, const ModelParameters& parameters,
                                const ScatterSpec& spec, const std::function<void(const std::string&)>& progress) {
  spec.validate();
  const Experiment experiment = as_read_by(recorded, parameters);
  const std::vector<double> ms = spec.m_values.empty() ? std::vector<double>{parameters.value("m")} : spec.m_values;
  const std::vector<SeedPair> pairs = scatter_seed_pairs(spec.vary, spec.seeds, spec.first_seed);

  // Reference compressions: a quarter, half and three quarters of the measured mean compression at
  // Pmax (of the first m's simulated mean when there are no measured curves).
  std::vector<double> measured_peak_mm;
  for (const Repetition& r : experiment.repetitions)
    if (r.has_curve()) measured_peak_mm.push_back(units::m_to_mm(r.compression_at_peak_m()));
  ScatterStudy out;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::vector<double> reference_mm;
  for (double m : ms) {
    ModelParameters p = parameters;
    p.set("m", m);
    if (progress) progress(experiment.id + ": m " + number_text(m) + ", " + std::to_string(spec.seeds) + " seeds (" + spec.vary + ")");
    const SeedRuns runs = simulate_seed_pairs(database, experiment, p, pairs, spec.run, spec.parallel_seeds, progress);
    out.simulated += runs.simulated, out.reused += runs.reused;
    out.run_ids.insert(out.run_ids.end(), runs.run_ids.begin(), runs.run_ids.end());
    if (reference_mm.empty()) {
      double base = 0.0;
      if (!measured_peak_mm.empty()) {
        base = std::accumulate(measured_peak_mm.begin(), measured_peak_mm.end(), 0.0) / double(measured_peak_mm.size());
      } else {
        for (const RunResult& r : runs.runs) base += units::m_to_mm(r.compression.compression_at_peak_m) / double(runs.runs.size());
      }
      reference_mm = {0.25 * base, 0.5 * base, 0.75 * base};
    }
    std::vector<double> bg;
    for (const RunResult& r : runs.runs) bg.push_back(r.bg_percent);
    nlohmann::ordered_json forces = nlohmann::ordered_json::array();
    for (double u : reference_mm)
      forces.push_back({{"compression_mm", u}, {"force_kN", spread_json(loading_force_at(runs.runs, units::mm_to_m(u)))}});
    std::vector<LoadingCurve> curves;
    for (const RunResult& r : runs.runs) curves.push_back(loading_curve(r));
    rows.push_back({{"m", m}, {"bg_percent", spread_json(bg)}, {"bg_values_percent", bg}, {"force_at_reference", forces},
                    {"curve_deviation_from_mean", deviation_json(curves, units::kN_to_N(experiment.pmax_kN))}, {"run_ids", runs.run_ids}});
    if (out.anatomy.is_null()) out.anatomy = preparation_anatomy(experiment, runs.runs, spec.run);
    if (out.curves.empty()) out.curves = curves;
  }
  // The measured repetitions' spread beside it.
  std::vector<double> meas_bg;
  for (const Repetition& r : experiment.repetitions)
    if (r.bg_percent) meas_bg.push_back(*r.bg_percent);
  std::vector<LoadingCurve> measured_curves;
  for (const Repetition& r : experiment.repetitions)
    if (r.has_curve()) measured_curves.push_back(loading_curve_of(r));
  nlohmann::ordered_json meas_forces = nlohmann::ordered_json::array();
  for (double u : reference_mm) {
    std::vector<double> f;
    for (const Repetition& r : experiment.repetitions)
      if (const auto v = r.has_curve() ? force_at_compression(r, units::mm_to_m(u)) : std::nullopt) f.push_back(units::N_to_kN(*v));
    meas_forces.push_back({{"compression_mm", u}, {"force_kN", spread_json(f)}});
  }
  // Ratio of Bg spreads to that of the first m (the paper: about 4x lower at m 3.87 than at m 2).
  for (auto& row : rows) {
    const double sd0 = rows.front()["bg_percent"]["sd"].get<double>(), sd = row["bg_percent"]["sd"].get<double>();
    const double r0 = rows.front()["bg_percent"]["range"].get<double>(), r = row["bg_percent"]["range"].get<double>();
    row["bg_sd_ratio_first_to_this"] = sd > 0 ? nlohmann::ordered_json(sd0 / sd) : nlohmann::ordered_json(nullptr);
    row["bg_range_ratio_first_to_this"] = r > 0 ? nlohmann::ordered_json(r0 / r) : nlohmann::ordered_json(nullptr);
  }
  out.json = {{"experiment", experiment.id},
              {"parameters", parameters_json(parameters)},
              {"seeds", spec.seeds},
              {"vary", spec.vary},
              {"seed_pairs", nlohmann::ordered_json::array()},
              {"by_m", rows},
              {"measured", {{"bg_percent", spread_json(meas_bg)}, {"force_at_reference", meas_forces},
                            {"curve_deviation_from_mean", deviation_json(measured_curves, units::kN_to_N(experiment.pmax_kN))}}},
              {"curve_deviation_definition", curve_deviation_definition},
              {"preparation", preparation_json(spec.run.preparation)},
              {"anatomy", out.anatomy},
              {"runs_simulated", out.simulated},
              {"runs_reused", out.reused}};
  for (const SeedPair& s : pairs) out.json["seed_pairs"].push_back({s.packing, s.strength});
  return out;
}

}  // namespace ugm
