// `ugmcalib fit`: the inverse analysis (calib/calibration.hpp) from the command line, with the
// result file and plot in results/ and progress with the best value and an ETA on stderr.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "apps/model_options.hpp"
#include "apps/experiment_loading.hpp"
#include "apps/gnuplot_figure.hpp"
#include "calib/calibration.hpp"
#include "calib/measured_band.hpp"
#include "calib/paper_procedure.hpp"
#include "calib/run_database.hpp"
#include "io/atomic_file.hpp"
#include "core/model_registry.hpp"
#include "core/number_text.hpp"
#include "io/safe_file_stem.hpp"
#include "core/units.hpp"

namespace ugm::apps {

namespace {

// A parameter's name from what a user typed: its name or an alias of the parameter table (E,
// sigma_w, Cw); anything else is returned as typed, to be refused where it is used.
std::string canonical_name(const std::string& typed) {
  const ParameterDeclaration* d = builtin_model_registry().find_parameter(typed);
  return d ? d->name : typed;
}

std::string names_fitted_by_default() {
  std::string names;
  for (const ParameterDeclaration& d : ModelParameters().declarations())
    if (d.fitted_by_default) names += (names.empty() ? "" : ",") + d.name;
  return names;
}

std::pair<std::string, std::string> split_assignment(const std::string& text, const std::string& option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw std::invalid_argument(option + " '" + text + "': expected NAME=VALUE");
  return {canonical_name(text.substr(0, eq)), text.substr(eq + 1)};
}

double parse_number(const std::string& text, const std::string& context) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
    throw std::invalid_argument(context + ": '" + text + "' is not a number");
  return v;
}

// The command line's search, resolved once the procedure is known ("" and -1 until then):
// Gauss-Newton for the joint fit (the main job in 88 runs, its intervals as honest as BOBYQA's in the
// coverage study, results/coverage-study.md), BOBYQA for the paper's stages and after --global; its points by
// default_max_evals; the uncertainty's difference step 20 % of each value after Gauss-Newton, 10 %
// after the others (command_line_jacobian_step).
FitSpec command_line_fit_spec() {
  FitSpec spec;
  spec.algorithm.clear();
  spec.max_evals = -1;
  spec.jacobian_step_relative = -1.0;
  return spec;
}

// Bg counts whole fractures (a few of 492 spheres in single_35kN), so its slope over a 10 % step of
// sigma_w is a difference of small counts: the same fit's standard error of sigma_w came out 35-50
// MPa at one point moved by 1e-14, and 30-35 MPa with 20 % steps. BOBYQA's fits keep 10 %, so that
// their recorded Jacobian runs are found again (and `diagnose` reuses them).
double command_line_jacobian_step(const std::string& algorithm) { return algorithm == "gauss-newton" ? 0.20 : 0.10; }

struct FitOptions {
  std::vector<std::string> experiments;
  std::string experiments_root = "experiments";
  std::string fit = names_fitted_by_default();
  std::vector<std::string> set, start, bounds;
  std::string params;
  std::string failure, weakening, fragments;  // empty: the --params file's, else the base model's
  FitSpec spec = command_line_fit_spec();
  std::string procedure = "joint";
  double initial_part_kN = 5.0;
  std::vector<double> m_candidates{2.0, 3.0, 3.87, 5.0, 7.0};
  bool fit_given = false;
  std::string name;  // of the result file; default: the experiment ids joined
  std::string db, out = "results";
  bool quiet = false, json = false;
};

// One experiment's measured band and fitted seeds; `name` is the figure's file stem.
void draw_fit(const Experiment& e, const ExperimentFit& part, const FitResult& r, const std::string& name, const std::filesystem::path& dir) {
  GnuplotFigure figure;
  figure.name = name;
  figure.csv = "series,compression_mm,force_kN,min_kN,max_kN\n";
  char row[160];
  std::size_t all_reps = 0;
  for (const BandPoint& p : measured_band(e).points) all_reps = std::max(all_reps, p.count);
  for (const BandPoint& p : measured_band(e).points) {
    if (p.count < all_reps) continue;  // the band ends where the first repetition ends
    std::snprintf(row, sizeof row, "band,%.4f,%.4f,%.4f,%.4f\n", units::m_to_mm(p.compression_m), units::N_to_kN(p.mean_force_N),
                  units::N_to_kN(p.min_force_N), units::N_to_kN(p.max_force_N));
    figure.csv += row;
  }
  std::string series;
  double bg_simulated = 0.0;
  for (const RunResult& run : part.best_runs) bg_simulated += run.bg_percent / double(part.best_runs.size());
  for (std::size_t k = 0; k < part.best_runs.size(); ++k) {
    const std::string id = "seed" + std::to_string(k + 1);
    for (const CurvePoint& p : part.best_runs[k].compression.curve) {
      if (p.unloading) break;
      std::snprintf(row, sizeof row, "%s,%.4f,%.4f,,\n", id.c_str(), units::m_to_mm(p.compression_m), units::N_to_kN(p.force_N));
      figure.csv += row;
    }
    char title[96];
    std::snprintf(title, sizeof title, "fitted, seed %zu (Bg %.2f %%)", k + 1, part.best_runs[k].bg_percent);
    series += ", \\\n  '' using 2:(strcol(1) eq '" + id + "' ? $3 : NaN) with lines lw 1.5 title " + gnuplot_string(title);
  }
  std::string fitted;
  for (const auto& [key, value] : r.json["parameters"].items()) {
    const ParameterDeclaration* d = builtin_model_registry().find_parameter(key);
    if (!d || !value.is_object() || !value.value("fitted", false)) continue;
    char text[96];
    std::snprintf(text, sizeof text, "%s %.4g%s", d->symbol.c_str(), value["value"].get<double>(), d->unit.empty() ? "" : (" " + d->unit).c_str());
    fitted += (fitted.empty() ? "" : ", ") + std::string(text);
  }
  char title[400];
  std::snprintf(title, sizeof title, "%s fit: %s; Bg measured %.2f %%, simulated %.2f %%", e.id.c_str(), fitted.c_str(),
                part.targets.bg_mean_percent, bg_simulated);
  figure.script_body = "set title " + gnuplot_string(title) + " noenhanced\n"
                       "set xlabel 'compression u_z (mm)'\nset ylabel 'P_z (kN)'\nset key left top\n"
                       "plot " + gnuplot_string(figure.name + ".csv") + " using 2:(strcol(1) eq 'band' ? $4 : NaN):(strcol(1) eq 'band' ? $5 : NaN) "
                       "with filledcurves fs transparent solid 0.25 lc rgb '#808080' title 'measured min-max band', \\\n"
                       "  '' using 2:(strcol(1) eq 'band' ? $3 : NaN) with lines lw 2.5 lc rgb 'black' title 'measured mean'" + series + "\n";
  draw(figure, dir);
}

void run(FitOptions o, RunFarm* farm) {
  // Everything is checked before the first simulation.
  std::vector<Experiment> experiments;
  for (const std::string& id : o.experiments) experiments.push_back(load_experiment_and_warn(id, o.experiments_root));
  check_fit_experiments(experiments);
  if (o.procedure == "paper" && experiments.size() > 1)
    throw std::invalid_argument("--procedure paper fits one experiment; give one --experiment, or --procedure joint for several");
  const Experiment& experiment = experiments.front();
  const std::string name = o.name.empty() ? fit_name_of(experiments) : o.name;
  if (!is_safe_file_stem(name))
    throw std::invalid_argument("--name '" + name.substr(0, 120) + "' (the result file's name, fit_<name>.json): expected " + safe_file_stem_rule +
                                (o.name.empty() ? "; the experiment ids joined are too long, give --name" : ""));
  FitSpec spec = o.spec;
  if (!o.params.empty()) spec.start = parameters_from_fit_file(o.params);
  if (!o.failure.empty()) spec.start.failure = o.failure;
  if (!o.weakening.empty()) spec.start.weakening = o.weakening;
  if (!o.fragments.empty()) spec.start.fragments = o.fragments;
  spec.fit.clear();
  for (std::size_t a = 0, b; a <= o.fit.size(); a = b + 1) {
    b = o.fit.find(',', a);
    if (b == std::string::npos) b = o.fit.size();
    const std::string name = canonical_name(o.fit.substr(a, b - a));
    if (name.empty()) continue;
    spec.start.value(name);  // unknown names fail here
    spec.fit.push_back(name);
  }
  for (const auto& text : o.set) {
    const auto [name, value] = split_assignment(text, "--set");
    if (std::find(spec.fit.begin(), spec.fit.end(), name) != spec.fit.end())
      throw std::invalid_argument("--set " + text + ": " + name + " is fitted; use --start to choose where the fit starts");
    spec.start.set(name, parse_number(value, "--set " + text));
  }
  for (const auto& text : o.start) {
    const auto [name, value] = split_assignment(text, "--start");
    spec.start.set(name, parse_number(value, "--start " + text));
  }
  for (const auto& text : o.bounds) {
    const auto [name, range] = split_assignment(text, "--bounds");
    const auto colon = range.find(':');
    if (colon == std::string::npos) throw std::invalid_argument("--bounds '" + text + "': expected NAME=LOWER:UPPER");
    spec.start.value(name);  // unknown names fail here
    spec.bounds[name] = {parse_number(range.substr(0, colon), "--bounds " + text), parse_number(range.substr(colon + 1), "--bounds " + text)};
  }
  // --global asks for a derivative-free local search after it, which Gauss-Newton is not.
  if (spec.algorithm.empty()) spec.algorithm = o.procedure == "paper" || spec.global ? "bobyqa" : "gauss-newton";
  if (spec.jacobian_step_relative < 0.0) spec.jacobian_step_relative = command_line_jacobian_step(spec.algorithm);
  if (spec.max_evals < 0) spec.max_evals = default_max_evals(spec.algorithm, o.procedure == "paper" ? 3 : spec.fit.size());
  spec.validate();
  for (const Experiment& e : experiments)
    measured_targets(e, spec.objective, static_cast<std::size_t>(std::max(1, spec.seeds)));  // data fit to be fitted?
  PaperProcedureSpec paper;
  if (o.procedure == "paper") {
    if (o.fit_given) throw std::invalid_argument("--fit " + o.fit + ": --procedure paper fits E_GPa, then sigma_w_MPa and cw, then reports m; leave --fit out");
    paper.base = spec;
    paper.initial_part_kN = o.initial_part_kN;
    paper.m_candidates = o.m_candidates;
    paper.validate(experiment);
  } else if (o.procedure != "joint") {
    throw std::invalid_argument("--procedure '" + o.procedure + "': unknown; expected joint or paper");
  }

  const std::filesystem::path db = default_run_database_path(o.db);
  std::function<void(const FitProgress&)> progress;
  if (!o.quiet) {
    std::cerr << "fitting " << name << ": " << (o.procedure == "paper" ? "the paper's staged procedure" : o.fit) << " with " << spec.algorithm << (spec.global ? " after " + spec.global_algorithm : "")
              << ", K = " << spec.seeds << " seeds per point, at most " << spec.max_evals << " evaluations; runs in " << db.string() << "\n";
    progress = [&spec](const FitProgress& f) {
      const double per_eval = f.elapsed_s / std::max(1, f.evaluation);
      // Gauss-Newton's budget holds its Jacobians, and its uncertainty adds their mirrors; the others'
      // central differences come after it.
      const int fitted = static_cast<int>(spec.fit.size());
      const int jacobian = spec.algorithm == "gauss-newton" ? fitted : 2 * fitted + 1;
      const int remaining = std::max(0, f.max_evaluations - f.evaluation) + jacobian;
      if (f.stage.find("stage 4") == 0) {  // the m scan: no objective, one point per candidate
        std::fprintf(stderr, "[%s, %d/%d done] %.0f s\n", f.stage.c_str(), f.evaluation, f.max_evaluations, f.elapsed_s);
        return;
      }
      std::string best;
      for (const auto& name : spec.fit) best += " " + name + " " + number_text(std::round(f.best.value(name) * 1000) / 1000);
      std::fprintf(stderr, "[%s %d/%d] objective %.3f, best %.3f at%s; %.0f s, ETA <= %.0f s\n", f.stage.c_str(), f.evaluation,
                   f.max_evaluations, f.objective, f.best_objective, best.c_str(), f.elapsed_s, per_eval * remaining);
    };
  }
  require_writable_folder(o.out);  // before the first simulation, not after the last
  check_run_options(spec.run);
  const FitResult result =
      o.procedure == "paper" ? run_paper_procedure({db, farm}, experiment, paper, progress) : run_fit({db, farm}, experiments, spec, progress);

  const std::filesystem::path out_dir = o.out;
  std::filesystem::create_directories(out_dir);
  const std::filesystem::path file = out_dir / ("fit_" + name + ".json");
  write_file_atomically(file, result.json.dump(2) + "\n");
  std::vector<std::string> figures;
  for (std::size_t e = 0; e < experiments.size(); ++e) {
    // one experiment: fit_<name>.png as ever; several: fit_<name>__<id>.png each
    std::string figure = "fit_" + name;
    if (experiments.size() > 1) figure += "__" + experiments[e].id;
    if (!is_safe_file_stem(figure)) figure = "fit_" + name + "__" + std::to_string(e + 1);
    draw_fit(experiments[e], result.experiments[e], result, figure, out_dir);
    figures.push_back((out_dir / (figure + ".png")).string());
  }
  if (o.json) {
    std::cout << result.json.dump() << "\n";
    return;
  }
  std::printf("%s: objective %.3f (chi2/dof %.2f), %d evaluations, %d DEM runs simulated, %d reused, %.0f s\n", name.c_str(),
              result.json["objective"].get<double>(), result.json["chi2_per_dof"].get<double>(), result.evaluations, result.runs_simulated,
              result.runs_reused, result.json["wall_s"].get<double>());
  for (const auto& name : spec.fit) {
    const auto& p = result.json["parameters"][name];
    if (p["stderr"].is_null())
      std::printf("  %-12s %10.4g   not identifiable\n", name.c_str(), p["value"].get<double>());
    else {
      // The floor the measured repetitions set: more seeds cannot narrow the interval below it.
      char floor[80] = "";
      if (p.contains("stderr_unlimited_seeds"))
        std::snprintf(floor, sizeof floor, "; with unlimited seeds +- %.3g", p["stderr_unlimited_seeds"].get<double>());
      std::printf("  %-12s %10.4g +- %-9.3g 95 %% [%.4g, %.4g]%s\n", name.c_str(), p["value"].get<double>(), p["stderr"].get<double>(),
                  p["ci95"][0].get<double>(), p["ci95"][1].get<double>(), floor);
    }
  }
  if (result.json.contains("m_from_seed_scatter")) {
    const auto& m = result.json["m_from_seed_scatter"];
    std::printf("  m from the seed scatter of Bg (measured sd %.3f %%):", m["measured_bg_sd_percent"].get<double>());
    for (const auto& c : m["candidates"])
      std::printf(" m %g: sd %.3f;", c["m"].get<double>(), c["bg_seed_sd_percent"].get<double>());
    std::printf(" estimate %s, 95 %% %s to %s\n", m["estimate"].dump().c_str(), m["ci95"][0].dump().c_str(), m["ci95"][1].dump().c_str());
  }
  for (const auto& w : result.json["warnings"]) std::printf("  warning: %s\n", w.get<std::string>().c_str());
  for (const ExperimentFit& part : result.experiments) {
    const BgSpread simulated = [&] {
      std::vector<double> bg;
      for (const RunResult& r : part.best_runs) bg.push_back(r.bg_percent);
      return bg_spread(bg);
    }();
    std::printf("  Bg%s%s: measured %.3f %% (sd %.3f over repetitions), simulated %.3f %% (sd %.3f over %d seeds)\n",
                experiments.size() > 1 ? " of " : "", experiments.size() > 1 ? part.experiment.c_str() : "", part.targets.bg_mean_percent,
                part.targets.bg_measured_sd_percent, simulated.mean_percent, simulated.stddev_percent, spec.seeds);
  }
  std::string wrote = file.string();
  for (const std::string& f : figures) wrote += ", " + f;
  std::printf("  wrote %s\n", wrote.c_str());
}

}  // namespace

void add_fit_command(CLI::App& app, RunFarm* farm) {
  auto o = std::make_shared<FitOptions>();
  CLI::App* cmd = app.add_subcommand("fit", "Fit model parameters to an experiment's measured curves and Bg (NLopt)");
  cmd->add_option("--experiment", o->experiments,
                  "experiment id under experiments/, or a folder with measurements; repeat it to fit several at once (one objective, "
                  "the same seeds)")
      ->required();
  cmd->add_option("--name", o->name, "name of the result, fit_<name>.json (default: the experiment ids joined by _and_)");
  cmd->add_option("--experiments-root", o->experiments_root, "where experiment ids are looked up")->capture_default_str();
  cmd->add_option("--fit", o->fit, "parameters to fit, comma-separated (" + builtin_model_registry().parameter_names_text() + ")")
      ->capture_default_str()
      ->each([o](const std::string&) { o->fit_given = true; });
  cmd->add_option("--procedure", o->procedure,
                  "joint: all --fit parameters at once on the whole objective; paper: the paper's stages (E on the initial curve "
                  "with breakage off, then sigma_w and Cw on Bg and the upper curve, then m from the seed scatter of Bg)")
      ->capture_default_str();
  cmd->add_option("--initial-part-kN", o->initial_part_kN, "--procedure paper: stage 1 fits E on the curve up to this force")
      ->capture_default_str();
  cmd->add_option("--m-candidates", o->m_candidates, "--procedure paper: values of m whose Bg seed scatter is set against the measured spread")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--set", o->set, "fix a parameter that is not fitted, NAME=VALUE (repeatable)");
  cmd->add_option("--start", o->start, "start point of a fitted parameter, NAME=VALUE (default: the paper's Table 3)");
  cmd->add_option("--bounds", o->bounds, "bounds of a fitted parameter, NAME=LOWER:UPPER");
  cmd->add_option("--params", o->params, "start from a previous result file (fit_*.json)");
  cmd->add_option("--failure", o->failure, "contact failure variant (default: the --params file's, else the base model's)");
  cmd->add_option("--weakening", o->weakening, "weakening variant (its own parameters can then be fitted, --fit NAME)");
  cmd->add_option("--fragments", o->fragments, "fragment variant of the sieve analysis");
  cmd->add_flag("--sieves", o->spec.objective.use_sieves,
                "one residual per size class beside Bg: the change of its retained share (where fragments went, which Bg cannot see)");
  cmd->add_option("--seeds", o->spec.seeds, "K seed pairs averaged per parameter point (common random numbers)")->capture_default_str();
  cmd->add_option("--algorithm", o->spec.algorithm,
                  "search: NLopt's bobyqa, sbplx, cobyla, neldermead on the sum of squares, or gauss-newton (least squares on the "
                  "residuals, GSL's trust-region dogleg, central differences at its answer; the default, except bobyqa with "
                  "--procedure paper or --global)");
  cmd->add_option("--jacobian-step", o->spec.jacobian_step_relative,
                  "the uncertainty's (and Gauss-Newton's) difference step, a fraction of each value (of 5 % of its bounds near zero); "
                  "default 0.2 with gauss-newton, 0.1 with the others");
  cmd->add_flag("--global", o->spec.global, "a global stage (DIRECT-L, half the evaluations) before the local search");
  cmd->add_option("--global-algorithm", o->spec.global_algorithm, "direct-l or crs2")->capture_default_str();
  cmd->add_option("--max-evals", o->spec.max_evals,
                  "most parameter points (each K simulations): 40 by default besides the Jacobian at the optimum; gauss-newton counts its "
                  "Jacobian points and takes at most 5 (n + 1) for n fitted parameters by default (the start, its Jacobian, four "
                  "iterations; it stops once a step moves each parameter by less than one standard error), and the uncertainty "
                  "adds n points, the mirrors of its last forward ones");
  add_threads_option(*cmd, o->spec.parallel_seeds, "seeds simulated at once (default: one per core); under mpirun, threads per worker rank");
  cmd->add_option("--cache", o->spec.run.cache_dir, "packing cache folder")->capture_default_str();
  add_preparation_options(*cmd, o->spec.run.preparation);
  add_target_inertial_number_option(*cmd, o->spec.run.target_inertial_number);
  cmd->add_option("--db", o->db, "run database (default: $UGMCALIB_DB, else ugmcalib-runs.sqlite here)");
  cmd->add_option("--out", o->out, "folder of fit_<name>.json and its plots")->capture_default_str();
  cmd->add_flag("--json", o->json, "print the result file on stdout");
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  cmd->callback([o, farm] { run(*o, farm); });
}

}  // namespace ugm::apps
