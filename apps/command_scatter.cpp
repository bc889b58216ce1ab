// `ugmcalib scatter`: the seed scatter of Bg and of the force for one or more Weibull moduli
// (calib/seed_scatter.hpp), a table, results/scatter_<experiment>.json and a plot of Bg against m.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "apps/model_options.hpp"
#include "apps/experiment_loading.hpp"
#include "apps/gnuplot_figure.hpp"
#include "calib/run_database.hpp"
#include "calib/seed_scatter.hpp"
#include "core/atomic_file.hpp"
#include "core/build_version.hpp"
#include "core/physics_version.hpp"

namespace ugm::apps {

namespace {

struct ScatterOptions {
  std::string experiment, experiments_root = "experiments", params;
  ScatterSpec spec;
  std::string db, out = "results";
  bool quiet = false, json = false;
};

void draw_scatter(const nlohmann::ordered_json& j, const std::filesystem::path& dir) {
  GnuplotFigure figure;
  figure.name = "scatter_" + j["experiment"].get<std::string>();
  figure.csv = "series,m,bg_percent,bg_min_percent,bg_max_percent,bg_sd_percent\n";
  char row[200];
  for (const auto& r : j["by_m"]) {
    const auto& b = r["bg_percent"];
    std::snprintf(row, sizeof row, "summary,%g,%.4f,%.4f,%.4f,%.4f\n", r["m"].get<double>(), b["mean"].get<double>(), b["min"].get<double>(),
                  b["max"].get<double>(), b["sd"].get<double>());
    figure.csv += row;
    for (const auto& v : r["bg_values_percent"]) {
      std::snprintf(row, sizeof row, "seed,%g,%.4f,,,\n", r["m"].get<double>(), v.get<double>());
      figure.csv += row;
    }
  }
  const auto& meas = j["measured"]["bg_percent"];
  std::string measured_lines;
  if (!meas.is_null()) {
    char t[200];
    std::snprintf(t, sizeof t, "set arrow from graph 0, first %.4f to graph 1, first %.4f nohead dt 2 lc rgb 'black'\n", meas["min"].get<double>(),
                  meas["min"].get<double>());
    measured_lines += t;
    std::snprintf(t, sizeof t, "set arrow from graph 0, first %.4f to graph 1, first %.4f nohead dt 2 lc rgb 'black'\n", meas["max"].get<double>(),
                  meas["max"].get<double>());
    measured_lines += t;
    std::snprintf(t, sizeof t, "set label 'measured min / max (%zu repetitions)' at graph 0.02, first %.4f offset 0,0.6 font 'Sans,9'\n",
                  meas["count"].get<std::size_t>(), meas["max"].get<double>());
    measured_lines += t;
  }
  figure.script_body = "set title " + gnuplot_string("Seed scatter of Bg against the Weibull modulus m: " + j["experiment"].get<std::string>() + ", " +
                       std::to_string(j["seeds"].get<int>()) + " seeds (" + j["vary"].get<std::string>() + ")") + " noenhanced\n" +
                       "set xlabel 'Weibull modulus m'\nset ylabel 'Bg (%)'\nset key left top\nset offsets 0.3, 0.3, 0, 0\n" + measured_lines +
                       "plot " + gnuplot_string(figure.name + ".csv") + " using 2:(strcol(1) eq 'seed' ? $3 : NaN) with points pt 7 ps 0.7 lc rgb '#a0a0c0' title 'one seed', \\\n"
                       "  '' using 2:(strcol(1) eq 'summary' ? $3 : NaN):4:5 with yerrorbars pt 5 ps 1.2 lw 2 lc rgb '#2040a0' title 'mean, min-max'\n";
  draw(figure, dir);
}

void run(const ScatterOptions& o) {
  o.spec.validate();
  const Experiment experiment = load_experiment_and_warn(o.experiment, o.experiments_root);
  const ModelParameters parameters = o.params.empty() ? ModelParameters{} : parameters_from_fit_file(o.params);
  const std::filesystem::path dir = o.out;
  require_writable_folder(dir);
  check_run_options(o.spec.run);
  const std::filesystem::path db_path = default_run_database_path(o.db);
  RunDatabase db(db_path);
  const std::int64_t study = db.begin_study("scatter", experiment.id,
                                            {{"params", o.params}, {"seeds", o.spec.seeds}, {"vary", o.spec.vary}, {"m", o.spec.m_values}});
  ScatterStudy s;
  try {
    s = seed_scatter_study(db_path, experiment, parameters, o.spec, [&](const std::string& line) {
      if (!o.quiet) std::cerr << line << "\n";
    });
  } catch (const std::exception& error) {
    db.finish_study(study, "failed", {{"error", error.what()}});
    throw;
  }
  for (std::int64_t id : s.run_ids) db.link_study_run(study, id, "seed");
  nlohmann::ordered_json j = s.json;
  j["params"] = o.params;
  j["study_id"] = study;
  j["code_version"] = build_version();
  j["physics_version"] = physics_version;
  // The study is done only once its results are on disk: a failure to write them fails it.
  const std::filesystem::path file = dir / ("scatter_" + experiment.id + ".json");
  try {
    write_file_atomically(file, j.dump(2) + "\n");
    draw_scatter(j, dir);
  } catch (const std::exception& error) {
    db.finish_study(study, "failed", {{"error", std::string("results not written: ") + error.what()}});
    throw;
  }
  db.finish_study(study, "done", j);
  if (o.json) {
    std::cout << j.dump() << "\n";
    return;
  }
  std::printf("%s, %d seeds (%s)\n%6s %9s %8s %8s %8s %8s %12s", experiment.id.c_str(), o.spec.seeds, o.spec.vary.c_str(), "m", "Bg mean %", "sd",
              "min", "max", "range", "sd ratio");
  for (const auto& f : j["by_m"].front()["force_at_reference"]) std::printf("   P at %.2f mm: sd kN", f["compression_mm"].get<double>());
  std::printf("\n");
  for (const auto& r : j["by_m"]) {
    const auto& b = r["bg_percent"];
    std::printf("%6g %9.3f %8.3f %8.3f %8.3f %8.3f %12s", r["m"].get<double>(), b["mean"].get<double>(), b["sd"].get<double>(), b["min"].get<double>(),
                b["max"].get<double>(), b["range"].get<double>(),
                r["bg_sd_ratio_first_to_this"].is_null() ? "n/a" : std::to_string(r["bg_sd_ratio_first_to_this"].get<double>()).substr(0, 5).c_str());
    for (const auto& f : r["force_at_reference"])
      std::printf(" %21s", f["force_kN"].is_null() ? "n/a" : std::to_string(f["force_kN"]["sd"].get<double>()).substr(0, 6).c_str());
    std::printf("\n");
  }
  const auto& mb = j["measured"]["bg_percent"];
  if (!mb.is_null())
    std::printf("%6s %9.3f %8.3f %8.3f %8.3f %8.3f\n", "meas.", mb["mean"].get<double>(), mb["sd"].get<double>(), mb["min"].get<double>(),
                mb["max"].get<double>(), mb["range"].get<double>());
  std::printf("%d DEM runs simulated, %d reused; wrote %s\n", s.simulated, s.reused, file.string().c_str());
}

}  // namespace

void add_scatter_command(CLI::App& app) {
  auto o = std::make_shared<ScatterOptions>();
  CLI::App* cmd = app.add_subcommand("scatter", "Seed scatter of Bg and of the force, for one or more Weibull moduli m");
  cmd->add_option("--experiment", o->experiment, "experiment id under experiments/, or a folder")->required();
  cmd->add_option("--experiments-root", o->experiments_root, "where experiment ids are looked up")->capture_default_str();
  cmd->add_option("--params", o->params, "fit result file (fit_*.json); default: the paper's Table 3");
  cmd->add_option("--seeds", o->spec.seeds, "N seed pairs per m")->capture_default_str();
  cmd->add_option("--vary", o->spec.vary, "strength (packing seed 1), packing (strength seed 1) or both")->capture_default_str();
  cmd->add_option("--m", o->spec.m_values, "Weibull moduli, comma-separated (default: the parameter set's)")->delimiter(',');
  add_threads_option(*cmd, o->spec.parallel_seeds, "seeds simulated at once (default: one per core)");
  cmd->add_option("--cache", o->spec.run.cache_dir, "packing cache folder")->capture_default_str();
  cmd->add_option("--db", o->db, "run database (default: $UGMCALIB_DB, else ugmcalib-runs.sqlite here)");
  cmd->add_option("--out", o->out, "folder of scatter_<experiment>.json and its plot")->capture_default_str();
  cmd->add_flag("--json", o->json, "print the result on stdout");
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  cmd->callback([o] { run(*o); });
}

}  // namespace ugm::apps
