#include "calib/paper_procedure.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <chrono>
#include <initializer_list>
#include <cmath>
#include <numeric>
#include <set>
#include <stdexcept>

#include "calib/measured_band.hpp"
#include "calib/run_database.hpp"
#include "core/number_text.hpp"

namespace ugm {

namespace {

// Stage 2 compares the curve above the initial part: 8 levels from there to 95 % of the way to Pmax.
std::vector<double> upper_level_fractions(const Experiment& e, double initial_part_kN) {
  const double f0 = (initial_part_kN - e.preload_kN) / (e.pmax_kN - e.preload_kN);
  std::vector<double> f;
  for (int k = 0; k < 8; ++k) f.push_back(f0 + (0.95 - f0) * k / 7.0);
  return f;
}

std::function<void(const FitProgress&)> prefixed(const std::function<void(const FitProgress&)>& progress, const std::string& stage) {
  if (!progress) return {};
  return [progress, stage](const FitProgress& f) {
    FitProgress g = f;
    g.stage = stage + ": " + f.stage;
    progress(g);
  };
}

nlohmann::ordered_json stage_summary(const std::string& name, const std::string& what, const FitResult& r) {
  nlohmann::ordered_json fitted;
  for (const auto& n : r.json["fitted"]) fitted[n.get<std::string>()] = r.json["parameters"][n.get<std::string>()];
  return {{"stage", name},         {"what", what},
          {"parameters", fitted},  {"objective", r.json["objective"]},
          {"objective_definition", r.json["objective_definition"]},
          {"evaluations", r.evaluations}, {"dem_runs", r.json["dem_runs"]},
          {"study_id", r.json["study_id"]}, {"wall_s", r.json["wall_s"]}, {"warnings", r.json["warnings"]}};
}

}  // namespace

void PaperProcedureSpec::validate(const Experiment& experiment) const {
  if (!(initial_part_kN > experiment.preload_kN && initial_part_kN < experiment.pmax_kN))
    throw std::invalid_argument("--initial-part-kN " + number_text(initial_part_kN) + ": expected a force between the preload (" +
                                number_text(experiment.preload_kN) + " kN) and Pmax (" + number_text(experiment.pmax_kN) + " kN) of " +
                                experiment.id);
  if (m_candidates.size() < 2) throw std::invalid_argument("--m-candidates: expected at least two values of m");
  for (double m : m_candidates)
    if (!(m > 0.0 && std::isfinite(m))) throw std::invalid_argument("--m-candidates: " + number_text(m) + " is not a Weibull modulus > 0");
  if (base.seeds < 2) throw std::invalid_argument("--seeds " + std::to_string(base.seeds) + ": the m stage needs a seed scatter, so K >= 2");
  FitSpec check = base;
  check.fit = {"E_GPa", "sigma_w_MPa", "cw"};
  check.validate();
}

MFromScatter m_for_scatter(const std::vector<double>& m, const std::vector<double>& seed_sd, double measured_sd) {
  std::vector<std::size_t> order(m.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return m[a] < m[b]; });
  const double floor = 1e-6;
  auto log_sd = [&](std::size_t k) { return std::log(std::max(seed_sd[order[k]], floor)); };
  const double target = std::log(std::max(measured_sd, floor));
  // Scatter falls as m rises: a spread larger than the smallest m gives lies below the range.
  if (target >= log_sd(0)) return {m[order.front()], true, false};
  if (target <= log_sd(order.size() - 1)) return {m[order.back()], false, true};
  for (std::size_t k = 0; k + 1 < order.size(); ++k) {
    const double a = log_sd(k), b = log_sd(k + 1);
    if ((target <= a && target >= b) || (target >= a && target <= b)) {
      const double t = a == b ? 0.5 : (target - a) / (b - a);
      return {m[order[k]] + t * (m[order[k + 1]] - m[order[k]]), false, false};
    }
  }
  return {m[order.back()], false, true};  // not monotonic beyond the last crossing
}

FitResult run_paper_procedure(const RunPlace& database, const Experiment& experiment, const PaperProcedureSpec& spec,
                              const std::function<void(const FitProgress&)>& progress) {
  spec.validate(experiment);
  const auto start_time = std::chrono::steady_clock::now();

  // Stage 1: E on the initial part, breakage off; the simulated tests stop at its end.
  Experiment initial_part = experiment;
  initial_part.pmax_kN = spec.initial_part_kN;
  FitSpec s1 = spec.base;
  s1.fit = {"E_GPa"};
  s1.start.breakage = false;
  s1.objective = ObjectiveSpec{};
  s1.objective.use_bg = false;
  s1.max_evals = std::min(spec.base.max_evals, 20);
  measured_targets(initial_part, s1.objective, static_cast<std::size_t>(s1.seeds));  // data reach the initial part?
  FitSpec s2 = spec.base;
  s2.fit = {"sigma_w_MPa", "cw"};
  s2.objective = ObjectiveSpec{};
  s2.objective.level_fractions = upper_level_fractions(experiment, spec.initial_part_kN);
  measured_targets(experiment, s2.objective, static_cast<std::size_t>(s2.seeds));

  const FitResult r1 = run_fit(database, initial_part, s1, prefixed(progress, "stage 1, E (breakage off)"));

  // Stage 2: sigma_w and Cw on Bg and the upper curve, E from stage 1.
  s2.start.set("E_GPa", r1.best.value("E_GPa"));
  const FitResult r2 = run_fit(database, experiment, s2, prefixed(progress, "stage 2, sigma_w and Cw"));

  // Stage 3: the joint uncertainty of the staged answer on the full objective (no search).
  FitSpec s3 = spec.base;
  s3.fit = {"E_GPa", "sigma_w_MPa", "cw"};
  s3.start = r2.best;
  s3.max_evals = 0;
  FitResult result = run_fit(database, experiment, s3, prefixed(progress, "stage 3, joint uncertainty"));

  // Stage 4: m from the seed scatter of Bg.
  RunDatabase db(database.file);
  const std::int64_t study = db.begin_study("calibration", experiment.id,
                                            {{"procedure", "paper"}, {"initial_part_kN", spec.initial_part_kN}, {"m_candidates", spec.m_candidates},
                                             {"seeds", spec.base.seeds}, {"stage_studies", {r1.json["study_id"], r2.json["study_id"], result.json["study_id"]}}});
  std::set<std::int64_t> all_runs;
  for (const FitResult* r : std::initializer_list<const FitResult*>{&r1, &r2, &result})
    for (const auto& id : r->json["run_ids"]) all_runs.insert(id.get<std::int64_t>());
  for (std::int64_t id : all_runs) db.link_study_run(study, id, "stage");
  std::vector<double> seed_sd, seed_mean;
  nlohmann::ordered_json table = nlohmann::ordered_json::array();
  int simulated = r1.runs_simulated + r2.runs_simulated + result.runs_simulated;
  int reused = r1.runs_reused + r2.runs_reused + result.runs_reused;
  for (std::size_t k = 0; k < spec.m_candidates.size(); ++k) {
    ModelParameters p = result.best;
    p.set("m", spec.m_candidates[k]);
    if (progress) {
      FitProgress f;
      f.stage = "stage 4, m from seed scatter: m " + number_text(p.value("m"));
      f.evaluation = static_cast<int>(k);
      f.max_evaluations = static_cast<int>(spec.m_candidates.size());
      f.best = p;
      f.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
      progress(f);
    }
    const SeedRuns runs = simulate_seeds(database, experiment, p, spec.base);
    simulated += runs.simulated, reused += runs.reused;
    std::vector<double> bg;
    for (const RunResult& r : runs.runs) bg.push_back(r.bg_percent);
    for (std::int64_t id : runs.run_ids) db.link_study_run(study, id, "m-scan"), all_runs.insert(id);
    const BgSpread spread = bg_spread(bg);
    seed_sd.push_back(spread.stddev_percent);
    seed_mean.push_back(spread.mean_percent);
    table.push_back({{"m", p.value("m")}, {"bg_mean_percent", seed_mean.back()}, {"bg_seed_sd_percent", seed_sd.back()},
                     {"bg_min_percent", *std::min_element(bg.begin(), bg.end())}, {"bg_max_percent", *std::max_element(bg.begin(), bg.end())},
                     {"run_ids", runs.run_ids}});
  }
  // The measured sd of n repetitions: a chi-square interval, s sqrt((n-1) / chi2_(1-a/2)) to
  // s sqrt((n-1) / chi2_(a/2)); with three repetitions it spans a factor of about 12.
  const double s = result.targets.bg_measured_sd_percent;  // the repetitions' own sd, never the floored or pooled one
  const double n = double(result.targets.bg_repetitions);
  const double sd_low = n > 1 ? s * std::sqrt((n - 1) / gsl_cdf_chisq_Pinv(0.975, n - 1)) : 0.0;
  const double sd_high = n > 1 ? s * std::sqrt((n - 1) / gsl_cdf_chisq_Pinv(0.025, n - 1)) : HUGE_VAL;
  const MFromScatter at = m_for_scatter(spec.m_candidates, seed_sd, s);
  const MFromScatter lo = m_for_scatter(spec.m_candidates, seed_sd, sd_high);  // more scatter: smaller m
  const MFromScatter hi = m_for_scatter(spec.m_candidates, seed_sd, sd_low);
  auto bound_text = [](const MFromScatter& b) -> nlohmann::ordered_json {
    if (b.below) return "below " + number_text(b.estimate);
    if (b.above) return "above " + number_text(b.estimate);
    return b.estimate;
  };
  nlohmann::ordered_json m_json = {
      {"method", "seed sd of Bg over the K seeds at each candidate m (E, sigma_w, Cw of stage 3), log(sd) interpolated linearly in m, "
                 "against the measured sd of the repetitions; the interval maps the 95 % chi-square interval of that sd"},
      {"measured_bg_sd_percent", s},
      {"measured_bg_sd_ci95_percent", {sd_low, std::isfinite(sd_high) ? nlohmann::ordered_json(sd_high) : nlohmann::ordered_json(nullptr)}},
      {"repetitions", result.targets.bg_repetitions},
      {"estimate", bound_text(at)},
      {"ci95", {bound_text(lo), bound_text(hi)}},
      {"m_used_by_the_parameter_set", result.best.value("m")},
      {"candidates", table}};
  std::vector<std::string> warnings = result.json["warnings"].get<std::vector<std::string>>();
  if (lo.below || hi.above || (n <= 3))
    warnings.push_back("m is poorly pinned by the seed scatter: the 95 % interval of the measured Bg spread of " +
                       std::to_string(result.targets.bg_repetitions) + " repetitions maps to m from " + bound_text(lo).dump() + " to " +
                       bound_text(hi).dump() + "; the parameter set keeps m = " + number_text(result.best.value("m")));

  nlohmann::ordered_json& out = result.json;
  out["procedure"] = "paper";
  out["stages"] = {stage_summary("1", "E alone on the curve from the preload to " + number_text(spec.initial_part_kN) +
                                          " kN, breakage switched off (simulated tests stop there)", r1),
                   stage_summary("2", "sigma_w and Cw on Bg and the curve above " + number_text(spec.initial_part_kN) +
                                          " kN, E fixed at stage 1's value", r2),
                   stage_summary("3", "joint uncertainty of E, sigma_w and Cw on the full objective at the staged answer (no search)", result)};
  out["m_from_seed_scatter"] = m_json;
  out["warnings"] = warnings;
  out["evaluations"] = r1.evaluations + r2.evaluations + result.evaluations;
  out["dem_runs"] = all_runs.size();
  out["runs_simulated"] = simulated;
  out["runs_reused"] = reused;
  out["run_ids"] = std::vector<std::int64_t>(all_runs.begin(), all_runs.end());
  out["run_keys"] = db.simulation_keys(out["run_ids"].get<std::vector<std::int64_t>>());
  out["study_id"] = study;
  out["algorithm"] = spec.base.algorithm + " per stage";
  out["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  db.finish_study(study, "done", out);
  result.evaluations = out["evaluations"];
  result.runs_simulated = simulated;
  result.runs_reused = reused;
  return result;
}

}  // namespace ugm
