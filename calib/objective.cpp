#include "calib/objective.hpp"

#include <cmath>
#include <stdexcept>

#include <gsl/gsl_statistics_double.h>

#include "calib/measured_band.hpp"
#include "core/number_text.hpp"
#include "core/units.hpp"

namespace ugm {

namespace {
double sample_sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  return gsl_stats_sd(v.data(), 1, v.size());
}
double mean_of(const std::vector<double>& v) { return gsl_stats_mean(v.data(), 1, v.size()); }
}  // namespace

nlohmann::ordered_json ObjectiveSpec::to_json() const {
  nlohmann::ordered_json j = {{"curve", use_curve},
          {"bg", use_bg},
          {"level_fractions", level_fractions},
          {"max_level_kN", max_level_kN ? nlohmann::ordered_json(*max_level_kN) : nlohmann::ordered_json(nullptr)},
          {"compression_floor_mm", compression_floor_mm},
          {"compression_floor_relative", compression_floor_relative},
          {"bg_floor_percent", bg_floor_percent},
          {"bg_floor_relative", bg_floor_relative}};
  // Written only when used, so the objective of every earlier fit reads as it did.
  if (use_sieves) j["sieves"] = {{"floor_percent", sieve_floor_percent}, {"floor_relative", sieve_floor_relative}};
  return j;
}

ObjectiveSpec objective_spec_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument(where + ": expected an object, got " + j.dump());
  ObjectiveSpec spec;
  auto number = [&](const nlohmann::json& from, const char* key, double& into, const std::string& at) {
    if (!from.contains(key)) return;
    const nlohmann::json& v = from[key];
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0.0)
      throw std::invalid_argument(at + "." + key + ": expected a number >= 0, got " + v.dump());
    into = v.get<double>();
  };
  auto flag = [&](const char* key, bool& into) {
    if (!j.contains(key)) return;
    if (!j[key].is_boolean()) throw std::invalid_argument(where + "." + key + ": expected true or false, got " + j[key].dump());
    into = j[key].get<bool>();
  };
  flag("curve", spec.use_curve);
  flag("bg", spec.use_bg);
  if (j.contains("level_fractions")) {
    const nlohmann::json& f = j["level_fractions"];
    if (!f.is_array() || f.empty()) throw std::invalid_argument(where + ".level_fractions: expected a list of fractions in (0, 1), got " + f.dump());
    spec.level_fractions.clear();
    for (const auto& v : f) {
      if (!v.is_number() || !(v.get<double>() > 0.0 && v.get<double>() < 1.0))
        throw std::invalid_argument(where + ".level_fractions: expected fractions in (0, 1), got " + v.dump());
      spec.level_fractions.push_back(v.get<double>());
    }
  }
  if (j.contains("max_level_kN") && !j["max_level_kN"].is_null()) {
    double kN = 0.0;
    number(j, "max_level_kN", kN, where);
    spec.max_level_kN = kN;
  }
  number(j, "compression_floor_mm", spec.compression_floor_mm, where);
  number(j, "compression_floor_relative", spec.compression_floor_relative, where);
  number(j, "bg_floor_percent", spec.bg_floor_percent, where);
  number(j, "bg_floor_relative", spec.bg_floor_relative, where);
  if (j.contains("sieves")) {
    const nlohmann::json& s = j["sieves"];
    if (!s.is_object()) throw std::invalid_argument(where + ".sieves: expected an object, got " + s.dump());
    spec.use_sieves = true;
    number(s, "floor_percent", spec.sieve_floor_percent, where + ".sieves");
    number(s, "floor_relative", spec.sieve_floor_relative, where + ".sieves");
  }
  return spec;
}

// A repetition's change of each class's retained share, pan first, in percent of what it weighed
// before; empty without both sieve analyses.
std::vector<double> measured_sieve_change_percent(const Repetition& r) {
  if (r.sieve_before_g.empty() || r.sieve_after_g.empty()) return {};
  std::vector<double> before{r.pan_before_g}, after{r.pan_after_g};
  before.insert(before.end(), r.sieve_before_g.begin(), r.sieve_before_g.end());
  after.insert(after.end(), r.sieve_after_g.begin(), r.sieve_after_g.end());
  double total_before = 0.0, total_after = 0.0;
  for (double g : before) total_before += g;
  for (double g : after) total_after += g;
  std::vector<double> change;
  for (std::size_t c = 0; c < before.size(); ++c) change.push_back(100.0 * (after[c] / total_after - before[c] / total_before));
  return change;
}

std::size_t coarsest_sieve_class(const Experiment& e) {
  std::size_t coarsest = 0;
  for (const Repetition& r : e.repetitions)
    for (std::size_t k = 0; k < r.sieve_before_g.size() && k < r.sieve_after_g.size(); ++k)
      if (r.sieve_before_g[k] > 0.0 || r.sieve_after_g[k] > 0.0) coarsest = std::max(coarsest, k + 1);
  return coarsest;
}

std::vector<double> simulated_sieve_change_percent(const RunResult& run) {
  std::vector<double> change;
  for (std::size_t c = 0; c < run.retained_after_percent.size(); ++c) change.push_back(run.retained_after_percent[c] - run.retained_before_percent[c]);
  return change;
}

std::string sieve_class_name(const std::vector<double>& sieves_mm, std::size_t c) {
  return c == 0 ? std::string("sieve pan") : "sieve " + number_text(sieves_mm.at(c - 1)) + " mm";
}


nlohmann::ordered_json MeasuredTargets::to_json() const {
  nlohmann::ordered_json levels = nlohmann::ordered_json::array();
  for (std::size_t l = 0; l < levels_N.size(); ++l)
    levels.push_back({{"force_kN", units::N_to_kN(levels_N[l])},
                      {"compression_mean_mm", units::m_to_mm(compression_mean_m[l])},
                      {"compression_measured_sd_mm", units::m_to_mm(compression_measured_sd_m[l])},
                      {"compression_sd_used_mm", units::m_to_mm(compression_sd_m[l])},
                      {"residual_scale_mm", units::m_to_mm(compression_scale_m[l])}});
  for (std::size_t l = 0; l < levels.size() && l < compression_seed_sd_m.size(); ++l)
    levels[l]["seed_sd_at_start_mm"] = units::m_to_mm(compression_seed_sd_m[l]);
  nlohmann::ordered_json j = {{"curve_repetitions", curve_repetitions}, {"levels", levels},  {"bg_repetitions", bg_repetitions},
          {"bg_mean_percent", bg_mean_percent},     {"bg_measured_sd_percent", bg_measured_sd_percent},
          {"bg_sd_used_percent", bg_sd_percent},    {"bg_seed_sd_at_start_percent", bg_seed_sd_percent},
          {"sd_used", pooled ? "the repetitions' sample sd pooled with the seed scatter at the start, floored (objective_definition)"
                             : "the repetitions' sample sd, floored (objective_definition)"},
          {"bg_residual_scale_percent", bg_scale_percent}, {"seeds", seeds}, {"pooled_with_seed_scatter", pooled},
          {"degrees_of_freedom", degrees_of_freedom()}};
  if (!sieve_classes.empty()) {
    nlohmann::ordered_json sieves = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < sieve_classes.size(); ++i) {
      nlohmann::ordered_json s = {{"class", sieve_class_name(sieves_mm, sieve_classes[i])},
                                  {"change_mean_percent", sieve_change_mean_percent[i]},
                                  {"measured_sd_percent", sieve_measured_sd_percent[i]},
                                  {"sd_used_percent", sieve_sd_percent[i]},
                                  {"residual_scale_percent", sieve_scale_percent[i]}};
      if (i < sieve_seed_sd_percent.size()) s["seed_sd_at_start_percent"] = sieve_seed_sd_percent[i];
      sieves.push_back(s);
    }
    j["sieve_repetitions"] = sieve_repetitions;
    j["sieves"] = sieves;
  }
  return j;
}

std::optional<double> first_crossing(const std::vector<double>& u, const std::vector<double>& f, double level) {
  return value_at_first_reach(f, u, level);  // the compression where the force first reaches the level
}

std::optional<double> first_crossing(const CompressionOutcome& test, double level) {
  std::vector<double> u, f;
  for (const CurvePoint& p : test.curve) {
    if (p.unloading) break;
    u.push_back(p.compression_m);
    f.push_back(p.force_N);
  }
  return first_crossing(u, f, level);
}

std::optional<double> first_crossing(const RunResult& run, double level) { return first_crossing(run.compression, level); }

double simulated_compression_at(const RunResult& run, double level) {
  return first_crossing(run, level).value_or(run.compression.compression_at_peak_m);
}

MeasuredTargets measured_targets(const Experiment& e, const ObjectiveSpec& spec, std::size_t seeds) {
  if (!e.has_measurements())
    throw std::invalid_argument("experiment " + e.id + " (" + e.definition_file.string() +
                                ") has no repetitions: a definition to simulate, not data to fit");
  if (seeds < 1) throw std::invalid_argument("seeds K = 0; expected at least 1");
  MeasuredTargets t;
  t.seeds = seeds;
  const double preload = units::kN_to_N(e.preload_kN), pmax = units::kN_to_N(e.pmax_kN);
  if (spec.use_curve)
    for (double fraction : spec.level_fractions) {
      const double level = preload + fraction * (pmax - preload);
      if (spec.max_level_kN && level > units::kN_to_N(*spec.max_level_kN)) continue;
      t.levels_N.push_back(level);
    }
  std::vector<double> bg;
  for (const Repetition& r : e.repetitions)
    if (r.bg_percent) bg.push_back(*r.bg_percent);
  for (const Repetition& r : e.repetitions)
    if (r.has_curve()) t.measured_level_compressions_m.emplace_back();
  for (double level : t.levels_N) {
    std::vector<double> u;
    for (const Repetition& r : e.repetitions) {
      if (!r.has_curve()) continue;
      const auto crossing = first_crossing(r.compression_m, r.force_N, level);
      if (!crossing)
        throw std::invalid_argument("experiment " + e.id + ", repetition " + r.id + " (" + r.curve_file.string() + "): never reaches " +
                                    number_text(units::N_to_kN(level)) + " kN; its peak is " + number_text(units::N_to_kN(r.peak_force_N())) + " kN");
      u.push_back(*crossing);
    }
    if (u.empty()) throw std::invalid_argument("experiment " + e.id + " has no measured curves to fit");
    t.curve_repetitions = u.size();
    for (std::size_t k = 0; k < u.size(); ++k) t.measured_level_compressions_m[k].push_back(u[k]);
    const double mean = mean_of(u);
    const double sd = std::max({sample_sd(u), units::mm_to_m(spec.compression_floor_mm), spec.compression_floor_relative * mean});
    t.compression_mean_m.push_back(mean);
    t.compression_measured_sd_m.push_back(sample_sd(u));
    t.compression_sd_m.push_back(sd);
    t.compression_scale_m.push_back(sd * std::sqrt(1.0 / double(u.size()) + 1.0 / double(seeds)));
  }
  if (spec.use_bg) {
    if (bg.empty()) throw std::invalid_argument("experiment " + e.id + " has no measured Bg (no sieve masses or bg_percent)");
    t.bg_repetitions = bg.size();
    t.bg_mean_percent = mean_of(bg);
    t.bg_measured_sd_percent = sample_sd(bg);
    t.bg_sd_percent = std::max({t.bg_measured_sd_percent, spec.bg_floor_percent, spec.bg_floor_relative * t.bg_mean_percent});
    t.bg_scale_percent = t.bg_sd_percent * std::sqrt(1.0 / double(bg.size()) + 1.0 / double(seeds));
  }
  if (spec.use_sieves) {
    std::vector<std::vector<double>> changes;
    const std::size_t coarsest = coarsest_sieve_class(e);
    for (const Repetition& r : e.repetitions) {
      std::vector<double> c = measured_sieve_change_percent(r);
      if (!c.empty()) changes.push_back(std::move(c));
    }
    if (changes.empty()) throw std::invalid_argument("experiment " + e.id + " has no sieve masses before and after; the sieves cannot be fitted");
    t.sieve_repetitions = changes.size();
    t.sieves_mm = e.sieves_mm;
    for (std::size_t c = 0; c <= coarsest; ++c) {
      std::vector<double> x;
      for (const auto& change : changes) x.push_back(change[c]);
      const double mean = mean_of(x);
      t.sieve_classes.push_back(c);
      t.sieve_change_mean_percent.push_back(mean);
      t.sieve_measured_sd_percent.push_back(sample_sd(x));
      const double sd = std::max({sample_sd(x), spec.sieve_floor_percent, spec.sieve_floor_relative * std::abs(mean)});
      t.sieve_sd_percent.push_back(sd);
      t.sieve_scale_percent.push_back(sd * std::sqrt(1.0 / double(x.size()) + 1.0 / double(seeds)));
    }
  }
  return t;
}

double MeasuredTargets::degrees_of_freedom() const {
  const std::size_t n = std::max(curve_repetitions, bg_repetitions);
  return pooled ? double(n + seeds) - 2.0 : std::max(1.0, double(n) - 1.0);
}

void pool_with_seed_scatter(MeasuredTargets& t, const ObjectiveSpec& spec, const std::vector<RunResult>& seeds) {
  const double k = double(seeds.size());
  if (seeds.size() < 2) return;
  auto pooled = [&](double measured_sd, std::size_t n, double seed_sd) {
    return std::sqrt(((double(n) - 1.0) * measured_sd * measured_sd + (k - 1.0) * seed_sd * seed_sd) / (double(n) + k - 2.0));
  };
  t.compression_seed_sd_m.clear();
  for (std::size_t l = 0; l < t.levels_N.size(); ++l) {
    std::vector<double> u;
    for (const RunResult& run : seeds) u.push_back(simulated_compression_at(run, t.levels_N[l]));
    const double seed_sd = sample_sd(u);
    t.compression_seed_sd_m.push_back(seed_sd);
    const double mean = t.compression_mean_m[l];
    const double s = std::max({pooled(t.compression_sd_m[l], t.curve_repetitions, seed_sd), units::mm_to_m(spec.compression_floor_mm),
                               spec.compression_floor_relative * mean});
    t.compression_sd_m[l] = s;
    t.compression_scale_m[l] = s * std::sqrt(1.0 / double(t.curve_repetitions) + 1.0 / k);
  }
  // The pooled covariance of the levels, shrunk towards its diagonal, on the pooled scales.
  const std::size_t levels = t.levels_N.size();
  if (levels > 0) {
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(levels), static_cast<Eigen::Index>(levels));
    auto accumulate = [&](const std::vector<std::vector<double>>& samples) {
      Eigen::VectorXd mean = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(levels));
      for (const auto& s : samples) mean += Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(levels));
      mean /= double(samples.size());
      for (const auto& s : samples) {
        const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(levels)) - mean;
        cov += d * d.transpose();
      }
    };
    std::vector<std::vector<double>> simulated(seeds.size());
    for (std::size_t k = 0; k < seeds.size(); ++k)
      for (double level : t.levels_N) simulated[k].push_back(simulated_compression_at(seeds[k], level));
    accumulate(t.measured_level_compressions_m);
    accumulate(simulated);
    cov /= double(t.curve_repetitions) + k - 2.0;
    constexpr double shrinkage = 0.3;
    Eigen::MatrixXd corr(cov.rows(), cov.cols());
    for (Eigen::Index i = 0; i < cov.rows(); ++i)
      for (Eigen::Index j = 0; j < cov.cols(); ++j) {
        const double c = cov(i, j) / std::sqrt(std::max(cov(i, i) * cov(j, j), 1e-300));
        corr(i, j) = i == j ? 1.0 : (1.0 - shrinkage) * c;
      }
    Eigen::MatrixXd scaled(cov.rows(), cov.cols());
    for (Eigen::Index i = 0; i < cov.rows(); ++i)
      for (Eigen::Index j = 0; j < cov.cols(); ++j)
        scaled(i, j) = corr(i, j) * t.compression_scale_m[static_cast<std::size_t>(i)] * t.compression_scale_m[static_cast<std::size_t>(j)];
    Eigen::LLT<Eigen::MatrixXd> llt(scaled);
    if (llt.info() == Eigen::Success) t.curve_covariance_cholesky = llt.matrixL();
  }
  if (spec.use_bg && t.bg_repetitions > 0) {
    std::vector<double> bg;
    for (const RunResult& run : seeds) bg.push_back(run.bg_percent);
    t.bg_seed_sd_percent = sample_sd(bg);
    t.bg_sd_percent = std::max({pooled(t.bg_sd_percent, t.bg_repetitions, t.bg_seed_sd_percent), spec.bg_floor_percent,
                                spec.bg_floor_relative * t.bg_mean_percent});
    t.bg_scale_percent = t.bg_sd_percent * std::sqrt(1.0 / double(t.bg_repetitions) + 1.0 / k);
  }
  if (spec.use_sieves) {
    t.sieve_seed_sd_percent.clear();
    for (std::size_t i = 0; i < t.sieve_classes.size(); ++i) {
      std::vector<double> x;
      for (const RunResult& run : seeds) x.push_back(simulated_sieve_change_percent(run).at(t.sieve_classes[i]));
      const double seed_sd = sample_sd(x);
      t.sieve_seed_sd_percent.push_back(seed_sd);
      t.sieve_sd_percent[i] = std::max({pooled(t.sieve_sd_percent[i], t.sieve_repetitions, seed_sd), spec.sieve_floor_percent,
                                        spec.sieve_floor_relative * std::abs(t.sieve_change_mean_percent[i])});
      t.sieve_scale_percent[i] = t.sieve_sd_percent[i] * std::sqrt(1.0 / double(t.sieve_repetitions) + 1.0 / k);
    }
  }
  t.pooled = true;
}

double Residuals::sum_of_squares() const {
  double s = 0.0;
  for (double r : values) s += r * r;
  return s;
}

Residuals residuals(const MeasuredTargets& t, const ObjectiveSpec& spec, const std::vector<RunResult>& seeds) {
  Residuals r;
  const std::size_t levels = t.levels_N.size();
  Eigen::VectorXd difference(static_cast<Eigen::Index>(levels));
  for (std::size_t l = 0; l < levels; ++l) {
    std::vector<double> u;
    for (const RunResult& run : seeds) u.push_back(simulated_compression_at(run, t.levels_N[l]));
    difference(static_cast<Eigen::Index>(l)) = mean_of(u) - t.compression_mean_m[l];
    r.names.push_back((t.curve_covariance_cholesky.size() ? "whitened u at " : "u at ") +
                      number_text(std::round(units::N_to_kN(t.levels_N[l]) * 100) / 100) + " kN");
  }
  if (levels > 0) {
    Eigen::VectorXd whitened(static_cast<Eigen::Index>(levels));
    if (t.curve_covariance_cholesky.size())
      whitened = t.curve_covariance_cholesky.triangularView<Eigen::Lower>().solve(difference);
    else
      for (std::size_t l = 0; l < levels; ++l) whitened(static_cast<Eigen::Index>(l)) = difference(static_cast<Eigen::Index>(l)) / t.compression_scale_m[l];
    for (std::size_t l = 0; l < levels; ++l) r.values.push_back(whitened(static_cast<Eigen::Index>(l)));
    r.repetitions.assign(levels, t.curve_repetitions);
  }
  if (spec.use_bg) {
    std::vector<double> bg;
    for (const RunResult& run : seeds) bg.push_back(run.bg_percent);
    r.values.push_back((mean_of(bg) - t.bg_mean_percent) / t.bg_scale_percent);
    r.names.push_back("Bg");
    r.repetitions.push_back(t.bg_repetitions);
  }
  if (spec.use_sieves)
    for (std::size_t i = 0; i < t.sieve_classes.size(); ++i) {
      std::vector<double> x;
      for (const RunResult& run : seeds) x.push_back(simulated_sieve_change_percent(run).at(t.sieve_classes[i]));
      r.values.push_back((mean_of(x) - t.sieve_change_mean_percent[i]) / t.sieve_scale_percent[i]);
      r.names.push_back(sieve_class_name(t.sieves_mm, t.sieve_classes[i]));
      r.repetitions.push_back(t.sieve_repetitions);
    }
  return r;
}

}  // namespace ugm
