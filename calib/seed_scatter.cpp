#include "calib/seed_scatter.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "calib/measured_band.hpp"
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
  if (vary != "strength" && vary != "packing" && vary != "both")
    throw std::invalid_argument("--vary '" + vary + "': expected strength, packing or both");
  for (double m : m_values)
    if (!(m > 0.0 && std::isfinite(m))) throw std::invalid_argument("--m " + number_text(m) + ": expected a Weibull modulus > 0");
}

std::vector<SeedPair> scatter_seed_pairs(const std::string& vary, int seeds) {
  std::vector<SeedPair> pairs;
  for (int k = 1; k <= seeds; ++k) {
    const auto s = static_cast<std::uint64_t>(k);
    pairs.push_back(vary == "strength" ? SeedPair{1, s} : vary == "packing" ? SeedPair{s, 1} : SeedPair{s, s});
  }
  return pairs;
}

ScatterStudy seed_scatter_study(const std::filesystem::path& database, const Experiment& experiment, const ModelParameters& parameters,
                                const ScatterSpec& spec, const std::function<void(const std::string&)>& progress) {
  spec.validate();
  const std::vector<double> ms = spec.m_values.empty() ? std::vector<double>{parameters.m} : spec.m_values;
  const std::vector<SeedPair> pairs = scatter_seed_pairs(spec.vary, spec.seeds);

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
    p.m = m;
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
    rows.push_back({{"m", m}, {"bg_percent", spread_json(bg)}, {"bg_values_percent", bg}, {"force_at_reference", forces}, {"run_ids", runs.run_ids}});
  }
  // The measured repetitions' spread beside it.
  std::vector<double> meas_bg;
  for (const Repetition& r : experiment.repetitions)
    if (r.bg_percent) meas_bg.push_back(*r.bg_percent);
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
              {"parameters", parameters.to_json()},
              {"seeds", spec.seeds},
              {"vary", spec.vary},
              {"seed_pairs", nlohmann::ordered_json::array()},
              {"by_m", rows},
              {"measured", {{"bg_percent", spread_json(meas_bg)}, {"force_at_reference", meas_forces}}},
              {"runs_simulated", out.simulated},
              {"runs_reused", out.reused}};
  for (const SeedPair& s : pairs) out.json["seed_pairs"].push_back({s.packing, s.strength});
  return out;
}

}  // namespace ugm
