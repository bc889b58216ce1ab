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
#include "io/atomic_file.hpp"
#include "core/build_version.hpp"
#include "io/packing_store.hpp"
#include "core/physics_version.hpp"

namespace ugm::apps {

namespace {

struct ScatterOptions {
  std::string experiment, experiments_root = "experiments", params;
  ScatterSpec spec;
  std::string db, out = "results";
  bool quiet = false, json = false;
  double speed_mm_per_s = 0.0;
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

// Every seed's loading path (first m), the paper's scatter measure in the title; and, beside it,
// the compression at Pmax of each seed against how far its top stood out (the lead of issue 14).
void draw_anatomy(const nlohmann::ordered_json& j, const std::vector<LoadingCurve>& curves, const std::filesystem::path& dir) {
  GnuplotFigure figure;
  figure.name = "scatter_" + j["experiment"].get<std::string>() + "_anatomy";
  figure.csv = "series,seed,compression_mm,force_kN,top_protrusion_mm,compression_at_pmax_mm\n";
  char row[200];
  for (std::size_t k = 0; k < curves.size(); ++k)
    for (std::size_t i = 0; i < curves[k].force_N.size(); ++i) {
      std::snprintf(row, sizeof row, "curve,%zu,%.5f,%.5f,,\n", k + 1, 1e3 * curves[k].compression_m[i], 1e-3 * curves[k].force_N[i]);
      figure.csv += row;
    }
  for (const auto& seed : j["anatomy"]["seeds"]) {
    std::snprintf(row, sizeof row, "seed,%llu,,,%.5f,%.5f\n", static_cast<unsigned long long>(seed["packing_seed"].get<std::uint64_t>()),
                  seed["top_protrusion_mm"].get<double>(), seed["compression_at_pmax_mm"].get<double>());
    figure.csv += row;
  }
  const auto& d = j["by_m"].front()["curve_deviation_from_mean"];
  char measure[200] = "fewer than 3 seeds";
  if (!d.is_null())
    std::snprintf(measure, sizeof measure, "deviation from the mean curve, median over %d triples %.0f %% (%.0f-%.0f %%)", d["triples"].get<int>(),
                  d["median_percent"].get<double>(), d["min_percent"].get<double>(), d["max_percent"].get<double>());
  const std::string csv = gnuplot_string(figure.name + ".csv");
  figure.script_body = "set terminal pngcairo size 1400,560 noenhanced font 'Sans,10'\nset output " + gnuplot_string(figure.name + ".png") +
                       "\nset multiplot layout 1,2 title " +
                       gnuplot_string(j["experiment"].get<std::string>() + ", " + std::to_string(curves.size()) + " seeds (" +
                                      j["vary"].get<std::string>() + "): " + measure) +
                       "\nset xlabel 'compression (mm)'\nset ylabel 'force (kN)'\nset key off\n"
                       "plot for [k=1:" + std::to_string(curves.size()) + "] " + csv +
                       " using 3:(strcol(1) eq 'curve' && $2 == k ? $4 : NaN) with lines lw 1.5 title sprintf('seed %d', k)\n"
                       "set xlabel 'top protrusion above the median surface (mm)'\nset ylabel 'compression at Pmax (mm)'\n"
                       "plot " + csv + " using 5:(strcol(1) eq 'seed' ? $6 : NaN) with points pt 7 ps 1.2 lc rgb '#2040a0'\n"
                       "unset multiplot\n";
  draw(figure, dir);
}

void run(ScatterOptions o, RunFarm* farm) {
  if (o.speed_mm_per_s > 0.0) o.spec.run.speed_mm_per_s = o.speed_mm_per_s;
  o.spec.validate();
  const Experiment experiment = load_experiment_and_warn(o.experiment, o.experiments_root);
  const ModelParameters parameters = o.params.empty() ? ModelParameters{} : parameters_from_fit_file(o.params);
  const std::filesystem::path dir = o.out;
  require_writable_folder(dir);
  check_run_options(o.spec.run);
  const std::filesystem::path db_path = default_run_database_path(o.db);
  RunDatabase db(db_path);
  const std::int64_t study = db.begin_study("scatter", experiment.id,
                                            {{"params", o.params}, {"seeds", o.spec.seeds}, {"first_seed", o.spec.first_seed}, {"vary", o.spec.vary}, {"m", o.spec.m_values},
                                             {"preparation", preparation_json(o.spec.run.preparation)},
                                             {"speed_mm_per_s", o.speed_mm_per_s > 0.0 ? nlohmann::json(o.speed_mm_per_s) : nlohmann::json(nullptr)},
                                             {"target_inertial_number", o.spec.run.target_inertial_number}});
  ScatterStudy s;
  try {
    s = seed_scatter_study({db_path, farm}, experiment, parameters, o.spec, [&](const std::string& line) {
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
    draw_anatomy(j, s.curves, dir);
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
  for (const auto& r : j["by_m"]) {
    const auto& d = r["curve_deviation_from_mean"];
    if (d.is_null()) continue;
    std::printf("m %g: curves deviate from their mean by %.1f %% (median over %d triples; %.1f-%.1f %%)", r["m"].get<double>(),
                d["median_percent"].get<double>(), d["triples"].get<int>(), d["min_percent"].get<double>(), d["max_percent"].get<double>());
    const auto& md = j["measured"]["curve_deviation_from_mean"];
    if (!md.is_null()) std::printf("; measured repetitions %.1f %%", md["median_percent"].get<double>());
    std::printf("\n");
  }
  std::printf("%-8s %9s %9s %10s %8s %12s %8s %12s %8s %6s %6s\n", "seed", "porosity", "at preload", "top out mm", "coord.", "handover mm/s",
              "mu_dep", "u(Pmax) mm", "Bg %", "head", "early");
  // Six significant digits, the exponent kept (a cut string made 4.9e-18 read 4.92222).
  auto cell = [](const nlohmann::ordered_json& v) {
    if (v.is_null()) return std::string("n/a");
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", v.get<double>());
    return std::string(text);
  };
  for (const auto& seed : j["anatomy"]["seeds"])
    std::printf("%-8s %9s %9s %10s %8s %12s %8s %12s %8s %6s %6s\n",
                (std::to_string(seed["packing_seed"].get<std::uint64_t>()) + "/" + std::to_string(seed["strength_seed"].get<std::uint64_t>())).c_str(),
                cell(seed["porosity_to_surface"]).c_str(), cell(seed["porosity_at_preload"]).c_str(), cell(seed["top_protrusion_mm"]).c_str(),
                cell(seed["coordination_number"]).c_str(), cell(seed["handover_rms_speed_mm_per_s"]).c_str(), cell(seed["deposition_friction"]).c_str(),
                cell(seed["compression_at_pmax_mm"]).c_str(), cell(seed["bg_percent"]).c_str(), cell(seed["head_contacts_at_preload"]).c_str(),
                cell(seed["fractures_below_20pct_pmax"]).c_str());
  std::printf("(head: spheres touching the head at the preload; early: fractures before 20 %% of Pmax)\n");
  std::printf("correlation with u(Pmax) / with Bg:");
  for (const auto& [name, c] : j["anatomy"]["correlations"].items())
    std::printf(" %s %s / %s;", name.c_str(), cell(c["with_compression_at_pmax"]).c_str(), cell(c["with_bg"]).c_str());
  std::printf("\n");
  std::printf("%d DEM runs simulated, %d reused; wrote %s\n", s.simulated, s.reused, file.string().c_str());
}

}  // namespace

void add_scatter_command(CLI::App& app, RunFarm* farm) {
  auto o = std::make_shared<ScatterOptions>();
  CLI::App* cmd = app.add_subcommand("scatter", "Seed scatter of Bg and of the force, for one or more Weibull moduli m");
  cmd->add_option("--experiment", o->experiment, "experiment id under experiments/, or a folder")->required();
  cmd->add_option("--experiments-root", o->experiments_root, "where experiment ids are looked up")->capture_default_str();
  cmd->add_option("--params", o->params, "fit result file (fit_*.json); default: the paper's Table 3");
  cmd->add_option("--seeds", o->spec.seeds, "N seed pairs per m")->capture_default_str();
  cmd->add_option("--first-seed", o->spec.first_seed, "seeds first-seed .. first-seed + N - 1 (a dataset's repetitions use 101, 102, ...: their packings are reused)")
      ->capture_default_str();
  cmd->add_option("--vary", o->spec.vary, "strength (packing seed first-seed), packing (strength seed first-seed) or both")->capture_default_str();
  cmd->add_option("--m", o->spec.m_values, "Weibull moduli, comma-separated (default: the parameter set's)")->delimiter(',');
  add_threads_option(*cmd, o->spec.parallel_seeds, "seeds simulated at once (default: one per core); under mpirun, threads per worker rank");
  add_preparation_options(*cmd, o->spec.run.preparation);
  add_target_inertial_number_option(*cmd, o->spec.run.target_inertial_number);
  add_speed_option(*cmd, o->speed_mm_per_s, "fixed head speed; default: controlled by the inertial number");
  cmd->add_option("--cache", o->spec.run.cache_dir, "packing cache folder")->capture_default_str();
  cmd->add_option("--db", o->db, "run database (default: $UGMCALIB_DB, else ugmcalib-runs.sqlite here)");
  cmd->add_option("--out", o->out, "folder of scatter_<experiment>.json and its plot")->capture_default_str();
  cmd->add_flag("--json", o->json, "print the result on stdout");
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  cmd->callback([o, farm] { run(*o, farm); });
}

}  // namespace ugm::apps
