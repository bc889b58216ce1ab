// `ugmcalib validate`: a fitted parameter set on held-out experiments (calib/validation.hpp), a
// table on the terminal, results/validation.json and one plot per experiment.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numeric>
#include <optional>

#include "apps/commands.hpp"
#include "apps/model_options.hpp"
#include "apps/experiment_loading.hpp"
#include "apps/gnuplot_figure.hpp"
#include "calib/run_database.hpp"
#include "calib/validation.hpp"
#include "io/atomic_file.hpp"
#include "io/safe_file_stem.hpp"
#include "core/build_version.hpp"
#include "io/packing_store.hpp"
#include "core/physics_version.hpp"
#include "core/units.hpp"

namespace ugm::apps {

namespace {

struct ValidateOptions {
  std::string params;
  std::vector<std::string> experiments;
  std::string experiments_root = "experiments";
  ValidationSpec spec;
  bool no_propagate = false, quiet = false, json = false;
  std::string db, out = "results", name = "validation";
};

void draw_validation(const Experiment& e, const ExperimentValidation& v, const std::filesystem::path& dir, const std::string& stem) {
  GnuplotFigure figure;
  figure.name = stem + "_" + e.id;
  figure.csv = "series,compression_mm,force_kN,min_kN,max_kN\n";
  char row[160];
  for (std::size_t k = 0; k < v.curve.compression_mm.size(); ++k) {
    std::snprintf(row, sizeof row, "band,%.4f,%.4f,%.4f,%.4f\n", v.curve.compression_mm[k], v.curve.measured_mean_kN[k], v.curve.measured_min_kN[k],
                  v.curve.measured_max_kN[k]);
    figure.csv += row;
  }
  for (std::size_t k = 0; k < v.curve.compression_mm.size(); ++k) {
    std::snprintf(row, sizeof row, "simulated_mean,%.4f,%.4f,,\n", v.curve.compression_mm[k], v.curve.simulated_mean_kN[k]);
    figure.csv += row;
  }
  for (std::size_t s = 0; s < v.runs.size(); ++s) {
    figure.csv += "\n";  // a blank line ends a gnuplot line: one curve per seed
    for (const CurvePoint& p : v.runs[s].compression.curve) {
      if (p.unloading) break;
      std::snprintf(row, sizeof row, "seed%zu,%.4f,%.4f,,\n", s + 1, units::m_to_mm(p.compression_m), units::N_to_kN(p.force_N));
      figure.csv += row;
    }
  }
  const auto& j = v.json;
  char title[300];
  std::snprintf(title, sizeof title,
                "%s, held out: curve error max %.1f %% (rms %.1f %%), %.0f %% inside the band; Bg simulated %.2f %% [%.2f, %.2f], measured %.2f %%",
                e.id.c_str(), j["curve_error_max_percent"].get<double>(), j["curve_error_rms_percent"].get<double>(),
                j["inside_band_percent"].get<double>(), j["bg_sim_mean_percent"].get<double>(), j["bg_sim_min_percent"].get<double>(),
                j["bg_sim_max_percent"].get<double>(), j["bg_meas_mean_percent"].get<double>());
  figure.script_body = "set title " + gnuplot_string(title) + " noenhanced font 'Sans,9'\n" +
                       "set xlabel 'compression u_z (mm)'\nset ylabel 'P_z (kN)'\nset key left top\n"
                       "plot " + gnuplot_string(figure.name + ".csv") + " using 2:(strcol(1) eq 'band' ? $4 : NaN):(strcol(1) eq 'band' ? $5 : NaN) "
                       "with filledcurves fs transparent solid 0.25 lc rgb '#808080' title 'measured min-max band', \\\n"
                       "  '' using 2:(strcol(1) eq 'band' ? $3 : NaN) with lines lw 2.5 lc rgb 'black' title 'measured mean', \\\n"
                       "  '' using 2:(strcol(1) eq 'simulated_mean' ? $3 : NaN) with lines lw 2.5 dt 2 lc rgb '#c03030' title 'simulated mean (" +
                       std::to_string(v.runs.size()) + " seeds)', \\\n"
                       "  '' using 2:(strcol(1)[1:4] eq 'seed' ? $3 : NaN) with lines lw 0.8 lc rgb '#e0a0a0' title 'simulated seeds'\n";
  draw(figure, dir);
}

// The preparation a fit file records (none before issue 14: those fits are packing-v2's).
std::optional<nlohmann::json> recorded_preparation(const std::filesystem::path& fit_file) {
  std::ifstream in(fit_file);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  if (!j.contains("preparation")) return preparation_json(PreparationSpec::legacy());
  return j["preparation"];
}

void run(const ValidateOptions& o, RunFarm* farm) {
  // Everything is read and checked before the first simulation.
  ValidationSpec spec = o.spec;
  spec.propagate = !o.no_propagate;
  spec.validate();
  const ModelParameters parameters = parameters_from_fit_file(o.params);
  const ParameterUncertainty uncertainty = parameter_uncertainty_from_fit_file(o.params);
  // Parameters hold for the specimens they were fitted on: say so when these are prepared otherwise.
  if (const std::optional<nlohmann::json> fitted_on = recorded_preparation(o.params)) {
    const nlohmann::json here = preparation_json(spec.run.preparation);
    if (*fitted_on != here)
      std::cerr << "warning: " << o.params << " was fitted on specimens prepared as " << fitted_on->dump() << "; validating on "
                << here.dump() << " (give the fit's preparation options to validate on its specimens)\n";
  }
  {
    std::ifstream in(o.params);
    take_fits_speed_control(target_inertial_number_of_fit(nlohmann::json::parse(in, nullptr, false), o.params), spec.run, o.params);
  }
  std::vector<Experiment> experiments;
  for (const auto& id : o.experiments) {
    experiments.push_back(load_experiment_and_warn(id, o.experiments_root));
    if (!experiments.back().has_measurements())
      throw std::invalid_argument(experiments.back().id + ": no repetitions, so nothing to validate against (" +
                                  experiments.back().definition_file.string() + ")");
  }
  if (!is_safe_file_stem(o.name)) throw std::invalid_argument("--name '" + o.name + "': expected " + safe_file_stem_rule);
  const std::filesystem::path dir = o.out;
  require_writable_folder(dir);
  check_run_options(o.spec.run);
  const std::filesystem::path db_path = default_run_database_path(o.db);
  RunDatabase db(db_path);
  const nlohmann::ordered_json arguments = {{"params", o.params}, {"experiments", o.experiments}, {"seeds", spec.seeds}, {"propagate", spec.propagate}};
  const std::int64_t study = db.begin_study("validation", o.experiments.front(), arguments);
  auto say = [&](const std::string& line) {
    if (!o.quiet) std::cerr << line << "\n";
  };
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::vector<ExperimentValidation> results;
  int simulated = 0, reused = 0;
  try {
    for (const Experiment& e : experiments) {
      results.push_back(validate_experiment({db_path, farm}, e, parameters, uncertainty, spec, say));
      for (const auto& id : results.back().json["run_ids"]) db.link_study_run(study, id.get<std::int64_t>(), e.id);
      simulated += results.back().simulated, reused += results.back().reused;
      rows.push_back(results.back().json);
    }
  } catch (const std::exception& error) {
    db.finish_study(study, "failed", {{"error", error.what()}});
    throw;
  }
  // Does the model rank the experiments by Bg as the measurements do?
  std::vector<std::size_t> by_sim(rows.size()), by_meas(rows.size());
  std::iota(by_sim.begin(), by_sim.end(), 0);
  std::iota(by_meas.begin(), by_meas.end(), 0);
  std::sort(by_sim.begin(), by_sim.end(), [&](auto a, auto b) { return rows[a]["bg_sim_mean_percent"] < rows[b]["bg_sim_mean_percent"]; });
  std::sort(by_meas.begin(), by_meas.end(), [&](auto a, auto b) { return rows[a]["bg_meas_mean_percent"] < rows[b]["bg_meas_mean_percent"]; });
  nlohmann::ordered_json sim_order = nlohmann::ordered_json::array(), meas_order = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < rows.size(); ++k) sim_order.push_back(rows[by_sim[k]]["id"]), meas_order.push_back(rows[by_meas[k]]["id"]);

  nlohmann::ordered_json out;
  out["params"] = o.params;
  out["parameters"] = parameters_json(parameters);
  out["propagated"] = spec.propagate ? nlohmann::ordered_json(uncertainty.names) : nlohmann::ordered_json::array();
  out["experiments"] = rows;
  out["bg_ranking"] = {{"simulated", sim_order}, {"measured", meas_order}, {"matches", by_sim == by_meas}};
  out["runs_simulated"] = simulated;
  out["runs_reused"] = reused;
  out["study_id"] = study;
  out["database"] = db_path.string();
  out["code_version"] = build_version();
  out["physics_version"] = physics_version;
  // The study is done only once its results are on disk: a failure to write them fails it.
  try {
    write_file_atomically(dir / (o.name + ".json"), out.dump(2) + "\n");
    for (std::size_t k = 0; k < experiments.size(); ++k) draw_validation(experiments[k], results[k], dir, o.name);
  } catch (const std::exception& error) {
    db.finish_study(study, "failed", {{"error", std::string("results not written: ") + error.what()}});
    throw;
  }
  db.finish_study(study, "done", out);
  if (o.json) {
    std::cout << out.dump() << "\n";
    return;
  }
  std::printf("%-14s %5s %10s %8s %10s %8s  %-23s %-23s %s\n", "experiment", "seeds", "err max %", "at mm", "err rms %", "in band",
              "Bg sim mean [min, max]", "Bg meas mean [min, max]", "misfit (Bg z, u at Pmax z)");
  for (const auto& r : rows) {
    char sim[40], meas[40];
    std::snprintf(sim, sizeof sim, "%.2f [%.2f, %.2f]", r["bg_sim_mean_percent"].get<double>(), r["bg_sim_min_percent"].get<double>(),
                  r["bg_sim_max_percent"].get<double>());
    std::snprintf(meas, sizeof meas, "%.2f [%.2f, %.2f]", r["bg_meas_mean_percent"].get<double>(), r["bg_meas_min_percent"].get<double>(),
                  r["bg_meas_max_percent"].get<double>());
    auto z_text = [](const nlohmann::ordered_json& m) {
      if (m["z"].is_null()) return std::string("n/a");
      char t[48];
      std::snprintf(t, sizeof t, "%.1f (%s)", m["z"].get<double>(), m["explained"].get<bool>() ? "explained" : "NOT explained");
      return std::string(t);
    };
    std::printf("%-14s %5d %10.1f %8.2f %10.1f %7.0f%%  %-23s %-23s %s, %s\n", r["id"].get<std::string>().c_str(), r["seeds"].get<int>(),
                r["curve_error_max_percent"].get<double>(), r["curve_error_max_at_mm"].get<double>(), r["curve_error_rms_percent"].get<double>(),
                r["inside_band_percent"].get<double>(), sim, meas, z_text(r["misfit"]["bg_percent"]).c_str(),
                z_text(r["misfit"]["compression_at_pmax_mm"]).c_str());
  }
  std::printf("Bg ranking: simulated %s, measured %s: %s\n", sim_order.dump().c_str(), meas_order.dump().c_str(),
              by_sim == by_meas ? "same" : "DIFFERENT");
  if (!uncertainty.not_propagated.empty())
    std::printf("not propagated (no interval in the fit file): %s\n", nlohmann::json(uncertainty.not_propagated).dump().c_str());
  std::printf("%d DEM runs simulated, %d reused; wrote %s\n", simulated, reused, (dir / (o.name + ".json")).string().c_str());
}

}  // namespace

void add_validate_command(CLI::App& app, RunFarm* farm) {
  auto o = std::make_shared<ValidateOptions>();
  CLI::App* cmd = app.add_subcommand("validate", "Simulate held-out experiments with fitted parameters and compare with their measurements");
  cmd->add_option("--params", o->params, "fit result file (fit_*.json)")->required();
  cmd->add_option("--experiment", o->experiments, "held-out experiment id or folder (repeatable)")->required();
  cmd->add_option("--experiments-root", o->experiments_root, "where experiment ids are looked up")->capture_default_str();
  cmd->add_option("--seeds", o->spec.seeds, "K seed pairs per experiment")->capture_default_str();
  cmd->add_flag("--no-propagate", o->no_propagate, "skip the +1 se runs that carry the fit's parameter uncertainty into the verdict");
  add_threads_option(*cmd, o->spec.parallel_seeds, "seeds simulated at once (default: one per core); under mpirun, threads per worker rank");
  cmd->add_option("--cache", o->spec.run.cache_dir, "packing cache folder")->capture_default_str();
  add_preparation_options(*cmd, o->spec.run.preparation);
  add_target_inertial_number_option(*cmd, o->spec.run.target_inertial_number);
  cmd->add_option("--db", o->db, "run database (default: $UGMCALIB_DB, else ugmcalib-runs.sqlite here)");
  cmd->add_option("--out", o->out, "folder of the validation file and plots")->capture_default_str();
  cmd->add_option("--name", o->name, "file stem: <name>.json, <name>_<experiment>.png")->capture_default_str();
  cmd->add_flag("--json", o->json, "print the validation file on stdout");
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  cmd->callback([o, farm] { run(*o, farm); });
}

}  // namespace ugm::apps
