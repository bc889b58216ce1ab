// `ugmcalib report reproduction`: each finding of MODEL.md §10 beside what the toolkit measures with
// a fitted parameter set — results/paper-reproduction.md, its JSON and its figures. Every number
// comes from runs in the run database (simulated when missing): K seeds of each experiment at the
// fitted parameters, a one-at-a-time sensitivity study and the seed-scatter study on the fitted
// experiment, and one run of it at the experiment's own (the paper's) head speed.

#include <CLI/CLI.hpp>
#include <gsl/gsl_statistics_double.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "apps/commands.hpp"
#include "apps/model_options.hpp"
#include "apps/experiment_loading.hpp"
#include "apps/reproduction_figures.hpp"
#include "calib/paper_findings.hpp"
#include "calib/paper_verdicts.hpp"
#include "calib/run_database.hpp"
#include "calib/seed_scatter.hpp"
#include "calib/validation.hpp"
#include "io/atomic_file.hpp"
#include "core/build_version.hpp"
#include "core/physics_version.hpp"
#include "core/units.hpp"

namespace ugm::apps {

namespace {

struct ReproductionOptions {
  std::string params = "results/fit_single_35kN.json";
  std::vector<std::string> experiments = {"single_20kN", "single_35kN", "dense_35kN", "dense_50kN"};
  std::string experiments_root = "experiments";
  int seeds = 8;              // equal-sphere (single size) experiments
  int gradation_seeds = 2;    // graded (dense) experiments: 15 000 particles a seed
  int sensitivity_seeds = 8;
  double sensitivity_step = 0.2;
  int scatter_seeds = 8;
  std::vector<double> m_values = {2.0, 3.87};
  bool paper_rate = true;
  int parallel = 0;
  std::string cache = ".ugmcalib-cache", db, out = "results", name = "paper-reproduction";
  bool quiet = false;
};

std::string verdict(bool holds) { return holds ? "yes" : "no"; }

void run(const ReproductionOptions& o, RunFarm* farm) {
  if (o.seeds < 1 || o.gradation_seeds < 1) throw std::invalid_argument("--seeds and --gradation-seeds must be at least 1");
  if (o.sensitivity_seeds < 2) throw std::invalid_argument("--sensitivity-seeds " + std::to_string(o.sensitivity_seeds) + ": at least 2 expected");
  if (!(o.sensitivity_step > 0.0 && o.sensitivity_step < 1.0))
    throw std::invalid_argument("--sensitivity-step " + fmt("%g", o.sensitivity_step) + ": expected 0 < step < 1");
  ScatterSpec scatter_spec;
  scatter_spec.seeds = o.scatter_seeds;
  scatter_spec.vary = "strength";
  scatter_spec.m_values = o.m_values;
  scatter_spec.run.cache_dir = o.cache;
  scatter_spec.parallel_seeds = o.parallel;
  scatter_spec.validate();
  check_run_options(scatter_spec.run);
  require_writable_folder(o.out);
  if (o.m_values.size() < 2) throw std::invalid_argument("--m: at least two values expected, to compare their scatter");

  // Everything is read and checked before the first simulation.
  const ModelParameters parameters = parameters_from_fit_file(o.params);
  const nlohmann::json fit = nlohmann::json::parse(std::ifstream(o.params));  // parameters_from_fit_file has checked it
  const std::string fitted_id = fit.value("experiment", "");
  std::vector<Experiment> experiments;
  for (const auto& id : o.experiments) {
    experiments.push_back(load_experiment_and_warn(id, o.experiments_root));
    if (!experiments.back().has_measurements())
      throw std::invalid_argument(experiments.back().id + ": no repetitions, so nothing to compare with (" +
                                  experiments.back().definition_file.string() + ")");
  }
  const auto fitted = std::find_if(experiments.begin(), experiments.end(), [&](const Experiment& e) { return e.id == fitted_id; });
  if (fitted == experiments.end())
    throw std::invalid_argument(o.params + ": fitted on '" + fitted_id + "', which is not among the report's experiments (--experiment)");
  const std::filesystem::path db_path = default_run_database_path(o.db);
  const RunPlace place{db_path, farm};
  auto say = [&](const std::string& line) {
    if (!o.quiet) std::cerr << line << "\n";
  };
  int simulated = 0, reused = 0;

  std::vector<ExperimentFindings> found;
  for (const Experiment& e : experiments) {
    ValidationSpec spec;
    spec.seeds = graded(e) ? o.gradation_seeds : o.seeds;
    spec.propagate = false;
    spec.parallel_seeds = o.parallel;
    spec.run.cache_dir = o.cache;
    ExperimentFindings x;
    x.experiment = &e;
    x.validation = validate_experiment(place, e, parameters, ParameterUncertainty{}, spec, say);
    simulated += x.validation.simulated, reused += x.validation.reused;
    std::vector<double> drops, exponents, inertial;
    for (const RunResult& r : x.validation.runs) {
      x.packings.push_back(packing_of_run(e, r, o.cache));
      x.histories.push_back(breakage_history(e, r, x.packings.back()));
      drops.push_back(largest_load_drop_kN(r.compression));
      exponents.push_back(loading_curve_exponent(r.compression));
      inertial.push_back(inertial_number_at_first_fracture(r));
    }
    x.fractures = fracture_distribution(e, x.validation.runs, x.packings);
    x.largest_drop_kN = mean_of(drops), x.exponent = mean_of(exponents), x.inertial_at_onset = mean_of(inertial);
    found.push_back(std::move(x));
  }

  say(fitted_id + ": one-at-a-time sensitivity, E, sigma_w and Cw at x(1 +- " + fmt("%g", o.sensitivity_step) + ")");
  FitSpec seeds;
  seeds.seeds = o.sensitivity_seeds;
  seeds.run.cache_dir = o.cache;
  seeds.parallel_seeds = o.parallel;
  const SensitivityStudy sensitivity = parameter_sensitivity(place, *fitted, parameters, {"E_GPa", "sigma_w_MPa", "cw"}, o.sensitivity_step,
                                                             std::min(5.0, 0.5 * fitted->pmax_kN), seeds);
  simulated += sensitivity.simulated, reused += sensitivity.reused;

  say(fitted_id + ": seed scatter of Bg against m");
  const ScatterStudy scatter = seed_scatter_study(place, *fitted, parameters, scatter_spec, say);
  simulated += scatter.simulated, reused += scatter.reused;

  double paper_rate_inertial = NAN, paper_rate_max_inertial = NAN;
  if (o.paper_rate) {
    say(fitted_id + ": seed (1, 1) at the experiment's head speed, " + fmt("%g", fitted->rate_mm_per_s) + " mm/s");
    RunOptions at_rate;
    at_rate.cache_dir = o.cache;
    at_rate.speed_mm_per_s = fitted->rate_mm_per_s;
    const SeedRuns r = simulate_seed_pairs(place, *fitted, parameters, {{1, 1}}, at_rate, o.parallel, say);
    simulated += r.simulated, reused += r.reused;
    paper_rate_inertial = inertial_number_at_first_fracture(r.runs.front());
    paper_rate_max_inertial = r.runs.front().compression.max_inertial_number;
  }

  // ---- the findings, one row each ----
  struct Row {
    std::string statement, measured, holds;
  };
  std::vector<Row> rows;
  {
    std::string text;
    for (const char* name : {"E_GPa", "sigma_w_MPa", "cw"}) {
      const auto& p = fit["parameters"][name];
      text += std::string(text.empty() ? "" : "; ") + name + " " + fmt("%.3g", p["value"].get<double>());
      if (p["ci95"].is_array()) text += " [" + fmt("%.3g", p["ci95"][0].get<double>()) + ", " + fmt("%.3g", p["ci95"][1].get<double>()) + "]";
      else text += " (not identifiable)";
    }
    const double paper[] = {45.0, 300.0, 0.3};
    std::vector<ParameterAgainstPaper> against;
    int k = 0;
    for (const char* name : {"E_GPa", "sigma_w_MPa", "cw"}) {
      const auto& p = fit["parameters"][name];
      against.push_back({name, paper[k++], std::nullopt});
      if (p["ci95"].is_array()) against.back().ci95 = std::pair{p["ci95"][0].get<double>(), p["ci95"][1].get<double>()};
    }
    rows.push_back({"Fitted on single_35kN: E = 45 GPa, sigma_w = 300 MPa, Cw = 0.3 (m = 3.87 fixed)", "fit on " + fitted_id + ": " + text,
                    paper_values_verdict(against)});
  }
  {
    std::string text;
    bool holds = true;
    for (const auto& x : found) {
      const double rms = x.validation.json["curve_error_rms_percent"].get<double>();
      text += std::string(text.empty() ? "" : "; ") + x.experiment->id + " rms " + fmt("%.0f", rms) + " %";
      if (!paper_verdict::is_dense_exception(graded(*x.experiment), x.experiment->pmax_kN))
        holds = holds && paper_verdict::curve_within_about_10_percent(rms);
    }
    rows.push_back({"P_z(u_z) within about 10 % of the measurements in all cases except dense above 40 kN",
                    text + " (rms of the relative error of the seed-mean force on the measured mean, over the band)", verdict(holds)});
  }
  for (const auto& x : found) {
    if (!paper_verdict::is_dense_exception(graded(*x.experiment), x.experiment->pmax_kN)) continue;
    const double signed_error = x.validation.json["curve_error_mean_signed_percent"].get<double>();
    rows.push_back({"Dense above 40 kN the model is too stiff, by about 20 % at 50 kN",
                    x.experiment->id + ": mean signed force error " + fmt("%+.0f", signed_error) + " %, largest " +
                        fmt("%+.0f", x.validation.json["curve_error_max_percent"].get<double>()) + " % at " +
                        fmt("%.2f", x.validation.json["curve_error_max_at_mm"].get<double>()) + " mm",
                    verdict(paper_verdict::too_stiff_by_about_20_percent(signed_error))});
  }
  {
    std::string text;
    bool holds = true;
    for (const auto& x : found) {
      const double d = x.bg_sim() - x.bg_meas();
      text += std::string(text.empty() ? "" : "; ") + x.experiment->id + " " + fmt("%+.2f", d);
      holds = holds && paper_verdict::bg_within_limit(d, paper_verdict::is_dense_exception(graded(*x.experiment), x.experiment->pmax_kN));
    }
    rows.push_back({"Bg within 0.5 percentage points of the test, except dense_50kN (1.2)", "simulated minus measured Bg (points): " + text,
                    verdict(holds)});
  }
  {
    std::map<std::string, std::vector<const ExperimentFindings*>> families;
    for (const auto& x : found) families[family(*x.experiment)].push_back(&x);
    std::string text;
    bool holds = true, any = false;
    for (auto& [fam, list] : families) {
      if (list.size() < 2) continue;
      std::sort(list.begin(), list.end(), [](auto a, auto b) { return a->experiment->pmax_kN < b->experiment->pmax_kN; });
      const auto* lo = list.front();
      const auto* hi = list.back();
      const double sim = hi->bg_sim() / lo->bg_sim(), meas = hi->bg_meas() / lo->bg_meas();
      text += std::string(text.empty() ? "" : "; ") + fam + " " + fmt("%.0f", lo->experiment->pmax_kN) + " -> " + fmt("%.0f", hi->experiment->pmax_kN) +
              " kN: x" + fmt("%.2f", sim) + " simulated, x" + fmt("%.2f", meas) + " measured";
      holds = holds && paper_verdict::roughly_doubles(sim);
      any = true;
    }
    rows.push_back({"Bg roughly doubles when Pmax rises by 15 kN, for both gradations", any ? text : "needs two loads of one gradation",
                    any ? verdict(holds) + " (x" + fmt("%g", paper_verdict::doubling_low) + " to x" + fmt("%g", paper_verdict::doubling_high) + " counted as roughly double)" : "not tested"});
  }
  {
    const ExperimentFindings *single = nullptr, *dense = nullptr;
    for (const auto& a : found)
      for (const auto& b : found)
        if (!graded(*a.experiment) && graded(*b.experiment) && a.experiment->pmax_kN == b.experiment->pmax_kN) single = &a, dense = &b;
    if (single && dense)
      rows.push_back({"Dense breaks much less than single size",
                      "at " + fmt("%.0f", single->experiment->pmax_kN) + " kN: Bg dense/single " + fmt("%.2f", dense->bg_sim() / single->bg_sim()) +
                          " simulated (" + fmt("%.2f", dense->bg_sim()) + " / " + fmt("%.2f", single->bg_sim()) + " %), " +
                          fmt("%.2f", dense->bg_meas() / single->bg_meas()) + " measured",
                      verdict(paper_verdict::breaks_much_less(dense->bg_sim() / single->bg_sim())) + " (below " + fmt("%g", paper_verdict::much_less_below_ratio) + " counted as much less)"});
    else
      rows.push_back({"Dense breaks much less than single size", "needs a single-size and a dense test at one load", "not tested"});
  }
  {
    std::vector<const ExperimentFindings*> sim, meas;
    for (const auto& x : found) sim.push_back(&x), meas.push_back(&x);
    std::sort(sim.begin(), sim.end(), [](auto a, auto b) { return a->bg_sim() < b->bg_sim(); });
    std::sort(meas.begin(), meas.end(), [](auto a, auto b) { return a->bg_meas() < b->bg_meas(); });
    std::string s, m;
    std::vector<std::string> sim_order, meas_order;
    for (std::size_t k = 0; k < sim.size(); ++k) {
      s += (k ? " < " : "") + sim[k]->experiment->id, m += (k ? " < " : "") + meas[k]->experiment->id;
      sim_order.push_back(sim[k]->experiment->id), meas_order.push_back(meas[k]->experiment->id);
    }
    rows.push_back({"The ranking of the cases by Bg is the same in model and test", "simulated " + s + "; measured " + m,
                    verdict(paper_verdict::same_ranking(sim_order, meas_order))});
  }
  {
    std::string text;
    bool parabolic = true;
    double single_drop = NAN, dense_drop = NAN;
    for (const auto& x : found) {
      text += std::string(text.empty() ? "" : "; ") + x.experiment->id + " b = " + fmt("%.2f", x.exponent) + ", largest drop " +
              fmt("%.2f", x.largest_drop_kN) + " kN";
      parabolic = parabolic && paper_verdict::roughly_parabolic(x.exponent);
      if (x.experiment->id == fitted_id || (!graded(*x.experiment) && std::isnan(single_drop))) single_drop = x.largest_drop_kN;
      if (graded(*x.experiment)) dense_drop = std::isnan(dense_drop) ? x.largest_drop_kN : std::max(dense_drop, x.largest_drop_kN);
    }
    const bool jumps = paper_verdict::jumps_as_the_paper(single_drop, dense_drop);
    rows.push_back({"Curves roughly parabolic with jumps (about 4 kN for single size) from breakage; much smaller jumps for dense",
                    text + " (b: exponent of P = a u^b from 10 to 90 % of Pmax; drops: mean over seeds of each run's largest)",
                    "parabolic: " + verdict(parabolic) + " (" + fmt("%g", paper_verdict::parabolic_low) + " <= b <= " + fmt("%g", paper_verdict::parabolic_high) +
                        "); jumps: " + verdict(jumps) + " (single " + fmt("%g", paper_verdict::single_jump_low_kN) + "-" +
                        fmt("%g", paper_verdict::single_jump_high_kN) + " kN, dense below " + fmt("%g", paper_verdict::dense_jump_below_share) +
                        " of it)"});
  }
  {
    auto e_of = [&](const std::string& name) -> const ParameterSensitivity& {
      return *std::find_if(sensitivity.parameters.begin(), sensitivity.parameters.end(), [&](auto& p) { return p.parameter == name; });
    };
    const auto &E = e_of("E_GPa"), &S = e_of("sigma_w_MPa"), &C = e_of("cw");
    auto el = [](const Elasticity& e) { return fmt("%+.2f", e.value) + " +- " + fmt("%.2f", e.stderr_); };
    const std::string to = " to " + fmt("%g", sensitivity.initial_force_kN) + " kN";
    rows.push_back({"E controls the initial stiffness", "elasticity of the secant stiffness" + to + ": E " + el(E.initial_stiffness) + ", sigma_w " +
                                                            el(S.initial_stiffness) + ", Cw " + el(C.initial_stiffness),
                    verdict(paper_verdict::controls(E.initial_stiffness, {S.initial_stiffness, C.initial_stiffness}))});
    rows.push_back({"sigma_w controls the amount of breakage (Bg) and barely the curve",
                    "elasticity of Bg: sigma_w " + el(S.bg) + ", E " + el(E.bg) + ", Cw " + el(C.bg) + "; of the stiffness above " +
                        fmt("%g", sensitivity.initial_force_kN) + " kN: sigma_w " + el(S.upper_stiffness),
                    verdict(paper_verdict::sigma_w_controls_bg(S, E, C))});
    rows.push_back({"Cw controls the curve above about 5 kN and barely Bg",
                    "elasticity of the secant stiffness from " + fmt("%g", sensitivity.initial_force_kN) + " kN to Pmax: Cw " + el(C.upper_stiffness) +
                        ", E " + el(E.upper_stiffness) + ", sigma_w " + el(S.upper_stiffness) + "; Cw on the initial stiffness " +
                        el(C.initial_stiffness) + ", on Bg " + el(C.bg),
                    paper_verdict::cw_controls_upper_curve(C, E, S, sensitivity.initial_force_kN)});
  }
  {
    const auto& levels = scatter.json["by_m"];
    const double sd_first = levels.front()["bg_percent"]["sd"].get<double>(), sd_last = levels.back()["bg_percent"]["sd"].get<double>();
    const paper_verdict::SdRatio r = paper_verdict::sd_ratio_interval(sd_first, sd_last, scatter_spec.seeds);
    const double m_first = levels.front()["m"].get<double>(), m_last = levels.back()["m"].get<double>();
    rows.push_back({"Seed scatter of Bg falls fast with m: about 4x lower at m = 3.87 than at m = 2 (four seeds each)",
                    "sd of Bg over " + std::to_string(scatter_spec.seeds) + " strength seeds: " + fmt("%.3f", sd_first) + " at m = " + fmt("%g", m_first) + ", " +
                        fmt("%.3f", sd_last) + " at m = " + fmt("%g", m_last) + ": ratio " + fmt("%.2f", r.ratio) + ", 95 % interval [" + fmt("%.2f", r.low) + ", " +
                        fmt("%.2f", r.high) + "]",
                    paper_verdict::scatter_falls_as_the_paper(r)});
  }
  {
    std::string text;
    bool top = true;
    for (const auto& x : found) {
      text += std::string(text.empty() ? "" : "; ") + x.experiment->id + " " + fmt("%.0f", x.fractures.upper_half_percent) + " %";
      top = top && paper_verdict::mostly(x.fractures.upper_half_percent);
    }
    rows.push_back({"Fractured particles sit mostly near the top", "share of the fractured particles in the upper half: " + text, verdict(top)});
    std::string coarse_text;
    bool coarse = true, any = false;
    for (const auto& x : found) {
      if (!graded(*x.experiment)) continue;
      double from_coarse = 0.0, specimen = 0.0;
      for (std::size_t c = 0; c < x.fractures.class_lower_mm.size(); ++c)
        if (x.fractures.class_lower_mm[c] >= paper_verdict::coarse_fraction_from_mm - 1e-9) from_coarse += x.fractures.fractured_volume_share_percent[c],
                                                                        specimen += x.fractures.specimen_volume_share_percent[c];
      coarse_text += std::string(coarse_text.empty() ? "" : "; ") + x.experiment->id + " " + fmt("%.0f", from_coarse) + " % (the fraction is " +
                     fmt("%.0f", specimen) + " % of the specimen)";
      coarse = coarse && paper_verdict::mostly(from_coarse);
      any = true;
    }
    rows.push_back({"In dense specimens most broken volume comes from the 11.2-16 mm fraction",
                    any ? "share of the fractured volume from particles of 11.2 mm and more: " + coarse_text : "no dense experiment",
                    any ? verdict(coarse) : "not tested"});
  }
  {
    std::string text = "at the controlled speed (I = " + fmt("%.2g", default_target_inertial_number) + ", decision 16): ";
    for (std::size_t k = 0; k < found.size(); ++k) text += (k ? ", " : "") + found[k].experiment->id + " " + fmt("%.1e", found[k].inertial_at_onset);
    if (o.paper_rate)
      text += "; at " + fmt("%g", fitted->rate_mm_per_s) + " mm/s on " + fitted_id + " (seed 1): " + fmt("%.1e", paper_rate_inertial) +
              " at the first fracture, largest after the preload " + fmt("%.1e", paper_rate_max_inertial);
    rows.push_back({"Inertial number below 2e-5 at the onset of breakage at the paper's loading rate", text,
                    o.paper_rate ? verdict(paper_verdict::quasi_static_at_onset(paper_rate_inertial)) : "not tested (--no-paper-rate)"});
  }
  rows.push_back({"The remaining misfit comes from Cw identified on single size alone, and from the simplistic fragment redistribution (not tested there)",
                  "see the curve and Bg rows of the dense experiments; the data here were made by this model at one Cw for every gradation",
                  "not tested here (the discrepancy analysis is its own issue)"});

  // ---- files ----
  const std::filesystem::path dir = o.out;
  std::filesystem::create_directories(dir);
  draw_curves(found, dir, o.name);
  draw_bg_against_load(found, dir, o.name);
  draw_scatter_against_m(scatter.json, dir, o.name);
  draw_fractures(found, dir, o.name);

  nlohmann::ordered_json j;
  j["params"] = o.params;
  j["parameters"] = parameters_json(parameters);
  j["fitted_experiment"] = fitted_id;
  nlohmann::ordered_json findings = nlohmann::ordered_json::array();
  for (const Row& r : rows) findings.push_back({{"paper", r.statement}, {"measured", r.measured}, {"holds", r.holds}});
  j["findings"] = findings;
  nlohmann::ordered_json per = nlohmann::ordered_json::array();
  for (const auto& x : found) {
    nlohmann::ordered_json e = x.validation.json;
    e["family"] = family(*x.experiment);
    e["pmax_kN"] = x.experiment->pmax_kN;
    e["loading_exponent"] = x.exponent;
    e["largest_drop_kN"] = x.largest_drop_kN;
    e["inertial_number_at_first_fracture"] = x.inertial_at_onset;
    e["fractured_upper_half_percent"] = x.fractures.upper_half_percent;
    e["fractured_height_share_percent"] = x.fractures.height_share_percent;
    e["fractured_volume_share_percent"] = x.fractures.fractured_volume_share_percent;
    e["specimen_volume_share_percent"] = x.fractures.specimen_volume_share_percent;
    e["size_class_lower_mm"] = x.fractures.class_lower_mm;
    per.push_back(e);
  }
  j["experiments"] = per;
  nlohmann::ordered_json sens = nlohmann::ordered_json::array();
  for (const auto& p : sensitivity.parameters)
    sens.push_back({{"parameter", p.parameter},
                    {"low", p.low},
                    {"high", p.high},
                    {"initial_stiffness", {{"elasticity", p.initial_stiffness.value}, {"stderr", p.initial_stiffness.stderr_}}},
                    {"upper_stiffness", {{"elasticity", p.upper_stiffness.value}, {"stderr", p.upper_stiffness.stderr_}}},
                    {"bg", {{"elasticity", p.bg.value}, {"stderr", p.bg.stderr_}}}});
  j["sensitivity"] = {{"experiment", fitted_id}, {"seeds", o.sensitivity_seeds}, {"relative_step", o.sensitivity_step},
                      {"initial_force_kN", sensitivity.initial_force_kN}, {"parameters", sens}};
  j["scatter"] = scatter.json;
  if (o.paper_rate)
    j["paper_rate"] = {{"experiment", fitted_id}, {"speed_mm_per_s", fitted->rate_mm_per_s}, {"inertial_number_at_first_fracture", paper_rate_inertial},
                       {"max_inertial_number_after_preload", paper_rate_max_inertial}};
  j["runs_simulated"] = simulated;
  j["runs_reused"] = reused;
  j["database"] = db_path.string();
  j["code_version"] = build_version();
  j["physics_version"] = physics_version;

  std::ostringstream md;
  md << "# The paper's findings beside the toolkit's\n\n"
     << "Made by `ugmcalib report reproduction --params " << o.params << "` (build " << build_version() << ", " << physics_version
     << "). Parameters: the fit file's (" << fit.value("experiment", "") << "): E " << fmt("%.1f", parameters.value("E_GPa")) << " GPa, sigma_w "
     << fmt("%.0f", parameters.value("sigma_w_MPa")) << " MPa, Cw " << fmt("%.2f", parameters.value("cw")) << ", m " << fmt("%g", parameters.value("m")) << ". Seeds: "
     << o.seeds << " per single-size experiment, " << o.gradation_seeds << " per dense one (15 000 particles each); sensitivity "
     << o.sensitivity_seeds << " seeds at x(1 +- " << o.sensitivity_step << "); scatter " << o.scatter_seeds << " strength seeds per m. "
     << simulated << " DEM runs simulated, " << reused << " reused from the run database (" << db_path.string() << "). Every number is also in `"
     << o.name << ".json`.\n\n"
     << "The measurements of the shipped experiments are synthetic (made by `ugmcalib synth` with this model at the paper's E 45 GPa, "
        "sigma_w 300 MPa, Cw 0.3, m 3.87; experiments/README.md). So a row on agreement between model and test measures how well the fit and "
        "the seeds recover the model's own behaviour, not the physics against a laboratory; rows on the model's behaviour (sensitivity, "
        "scatter, where particles break) are about the model itself.\n\n"
     << "| # | the paper (MODEL.md §10) | measured here | holds? |\n|---|---|---|---|\n";
  for (std::size_t k = 0; k < rows.size(); ++k) md << "| " << k + 1 << " | " << rows[k].statement << " | " << rows[k].measured << " | " << rows[k].holds << " |\n";
  md << "\n## Curves against the measured bands\n\n![curves](" << o.name << "_curves.png)\n\n"
     << "| experiment | seeds | curve error max (at) | rms | inside band | Bg sim mean [min, max] | Bg measured mean [min, max] | u at Pmax sim / measured |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& x : found) {
    const auto& v = x.validation.json;
    md << "| " << x.experiment->id << " | " << v["seeds"].get<int>() << " | " << fmt("%+.1f", v["curve_error_max_percent"].get<double>()) << " % ("
       << fmt("%.2f", v["curve_error_max_at_mm"].get<double>()) << " mm) | " << fmt("%.1f", v["curve_error_rms_percent"].get<double>()) << " % | "
       << fmt("%.0f", v["inside_band_percent"].get<double>()) << " % | " << fmt("%.2f", v["bg_sim_mean_percent"].get<double>()) << " ["
       << fmt("%.2f", v["bg_sim_min_percent"].get<double>()) << ", " << fmt("%.2f", v["bg_sim_max_percent"].get<double>()) << "] | "
       << fmt("%.2f", v["bg_meas_mean_percent"].get<double>()) << " [" << fmt("%.2f", v["bg_meas_min_percent"].get<double>()) << ", "
       << fmt("%.2f", v["bg_meas_max_percent"].get<double>()) << "] | " << fmt("%.2f", v["compression_at_pmax_sim_mean_mm"].get<double>()) << " / "
       << fmt("%.2f", v["compression_at_pmax_meas_mean_mm"].get<double>()) << " mm |\n";
  }
  md << "\n## Bg against the load\n\n![Bg against load](" << o.name << "_bg_load.png)\n\n"
     << "Points: each experiment's simulated seeds and measured repetitions at its Pmax (mean, min-max). Dashed: the Bg reached by each load "
        "during the most loaded test of each gradation (particles fractured while the force stayed at or below it, mean over seeds). It "
        "runs below a test stopped at that load, which adds the fractures of its unloading and has its own time step.\n"
     << "\n## Seed scatter of Bg against m\n\n![scatter](" << o.name << "_bg_scatter_m.png)\n\n"
     << "\n## Where particles break\n\n![fractures](" << o.name << "_fractures.png)\n\n"
     << "Height: the particle's centre at its first fracture over the specimen height then (packing top less the compression). Size: the volume "
        "of fractured particles per sieve class, beside the class's share of the specimen.\n"
     << "\n## Sensitivity (" << fitted_id << ", " << o.sensitivity_seeds << " seeds, common random numbers)\n\n"
     << "| parameter | low / high | secant stiffness to " << fmt("%g", sensitivity.initial_force_kN) << " kN | secant stiffness above | Bg |\n|---|---|---|---|---|\n";
  for (const auto& p : sensitivity.parameters)
    md << "| " << p.parameter << " | " << fmt("%.4g", p.low) << " / " << fmt("%.4g", p.high) << " | " << fmt("%+.2f", p.initial_stiffness.value) << " +- "
       << fmt("%.2f", p.initial_stiffness.stderr_) << " | " << fmt("%+.2f", p.upper_stiffness.value) << " +- " << fmt("%.2f", p.upper_stiffness.stderr_)
       << " | " << fmt("%+.2f", p.bg.value) << " +- " << fmt("%.2f", p.bg.stderr_) << " |\n";
  md << "\nElasticities d ln(output) / d ln(parameter) of the seed means between x(1 - step) and x(1 + step); +- one standard error from "
        "the per-seed paired differences.\n";

  write_file_atomically(dir / (o.name + ".json"), j.dump(2) + "\n");
  write_file_atomically(dir / (o.name + ".md"), md.str());
  std::printf("%-4s %-60s %s\n", "#", "finding", "holds?");
  for (std::size_t k = 0; k < rows.size(); ++k) std::printf("%-4zu %-60.60s %s\n", k + 1, rows[k].statement.c_str(), rows[k].holds.c_str());
  std::printf("%d DEM runs simulated, %d reused; wrote %s\n", simulated, reused, (dir / (o.name + ".md")).string().c_str());
}

}  // namespace

void add_reproduction_report(CLI::App& report, RunFarm* farm) {
  auto o = std::make_shared<ReproductionOptions>();
  CLI::App* c = report.add_subcommand("reproduction", "Put each finding of the paper (MODEL.md §10) beside the toolkit's measurement: results/paper-reproduction.md");
  c->add_option("--params", o->params, "fit result file whose parameters are used")->capture_default_str();
  c->add_option("--experiment", o->experiments, "experiments compared (repeatable); the fit's experiment among them")->capture_default_str();
  c->add_option("--experiments-root", o->experiments_root, "where experiment ids are looked up")->capture_default_str();
  c->add_option("--seeds", o->seeds, "seed pairs per single-size (equal-sphere) experiment")->capture_default_str();
  c->add_option("--gradation-seeds", o->gradation_seeds, "seed pairs per graded (dense) experiment")->capture_default_str();
  c->add_option("--sensitivity-seeds", o->sensitivity_seeds, "seeds of the one-at-a-time sensitivity study")->capture_default_str();
  c->add_option("--sensitivity-step", o->sensitivity_step, "relative step of the sensitivity study")->capture_default_str();
  c->add_option("--scatter-seeds", o->scatter_seeds, "strength seeds per m in the scatter study")->capture_default_str();
  c->add_option("--m", o->m_values, "Weibull moduli of the scatter study")->delimiter(',')->capture_default_str();
  c->add_flag("!--no-paper-rate", o->paper_rate, "skip the run at the experiment's own head speed (the inertial-number row)");
  add_threads_option(*c, o->parallel, "seeds simulated at once (default: one per core)");
  c->add_option("--cache", o->cache, "packing cache folder")->capture_default_str();
  c->add_option("--db", o->db, "run database (default: $UGMCALIB_DB, else ugmcalib-runs.sqlite here)");
  c->add_option("--out", o->out, "report folder")->capture_default_str();
  c->add_option("--name", o->name, "file stem of the report, its JSON and figures")->capture_default_str();
  c->add_flag("--quiet", o->quiet, "no progress on stderr");
  c->callback([o, farm] { run(*o, farm); });
}

}  // namespace ugm::apps
