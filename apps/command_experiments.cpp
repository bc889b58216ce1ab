// `ugmcalib experiments list | show ID`: what the data folders hold, checked by the one loader.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "apps/experiment_loading.hpp"
#include "apps/gnuplot_figure.hpp"
#include "calib/curve_scatter.hpp"
#include "calib/measured_band.hpp"
#include "io/experiment.hpp"
#include "io/input_file.hpp"
#include "core/units.hpp"

namespace ugm::apps {

namespace {

std::string gradation_text(const Experiment& e) {
  char text[128];
  if (e.dem.kind == DemRepresentation::Kind::equal) {
    std::snprintf(text, sizeof text, "equal %.4g mm spheres", e.dem.diameter_mm);
    return text;
  }
  double d_min = 0.0, d_max = 0.0;
  for (std::size_t k = 0; k < e.gradation_sieves_mm.size(); ++k) {
    if (e.gradation_passing_percent[k] <= 0.0) d_min = e.gradation_sieves_mm[k];
    if (d_max == 0.0 && e.gradation_passing_percent[k] >= 100.0) d_max = e.gradation_sieves_mm[k];
  }
  std::snprintf(text, sizeof text, "graded %.4g-%.4g mm", d_min, d_max);
  return text;
}

struct ListOptions {
  std::string root = "experiments";
  bool json = false;
};

void list(const ListOptions& o) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(o.root)) throw std::invalid_argument("experiments list: no folder '" + o.root + "'");
  // An entry that cannot even be looked at (a symlink loop, no permission) is reported and
  // counted; the others are still listed.
  std::vector<fs::path> folders;
  int failures = 0;
  std::error_code error;
  for (fs::directory_iterator it(o.root, error), end; !error && it != end; it.increment(error)) {
    std::error_code entry_error;
    const bool has_definition = fs::exists(it->path() / "experiment.json", entry_error);
    if (entry_error) {
      ++failures;
      std::cerr << "ugmcalib: error: " << it->path().string() << ": cannot be read (" << entry_error.message() << "); skipped\n";
    } else if (has_definition) {
      folders.push_back(it->path());
    }
  }
  if (error) throw std::invalid_argument("experiments list: folder '" + o.root + "' cannot be read (" + error.message() + ")");
  std::sort(folders.begin(), folders.end());
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  if (!o.json) std::printf("%-14s %-24s %8s %5s  %s\n", "id", "gradation (DEM)", "Pmax kN", "reps", "provenance");
  for (const auto& folder : folders) {
    try {
      const Experiment e = load_experiment_and_warn(folder.string());
      if (o.json)
        rows.push_back({{"id", e.id}, {"gradation", gradation_text(e)}, {"pmax_kN", e.pmax_kN},
                        {"repetitions", e.repetitions.size()}, {"provenance", e.provenance_kind}});
      else
        std::printf("%-14s %-24s %8.1f %5zu  %s\n", e.id.c_str(), gradation_text(e).c_str(), e.pmax_kN, e.repetitions.size(),
                    printable(e.provenance_kind).c_str());
    } catch (const std::exception& error) {
      ++failures;
      std::cerr << "ugmcalib: error: " << error.what() << "\n";
    }
  }
  if (o.json) std::cout << rows.dump(2) << "\n";
  if (failures > 0) throw std::runtime_error(std::to_string(failures) + " experiment folder(s) under " + o.root + " failed to load");
}

struct ShowOptions {
  std::string experiment;
  std::string root = "experiments";
  std::string plot;
  bool json = false;
};

void draw_band(const Experiment& e, const MeasuredBand& band, const std::filesystem::path& png) {
  GnuplotFigure figure;
  figure.name = png.stem().string();
  figure.csv = "series,compression_mm,force_kN,min_kN,max_kN\n";
  char row[128];
  std::size_t all_reps = 0;
  for (const BandPoint& p : band.points) all_reps = std::max(all_reps, p.count);
  for (const BandPoint& p : band.points) {
    if (p.count < all_reps) continue;  // the band ends where the first repetition ends
    std::snprintf(row, sizeof row, "band,%.4f,%.4f,%.4f,%.4f\n", units::m_to_mm(p.compression_m), units::N_to_kN(p.mean_force_N),
                  units::N_to_kN(p.min_force_N), units::N_to_kN(p.max_force_N));
    figure.csv += row;
  }
  // A repetition's id is text from someone else's file: it reaches the script only as a quoted
  // title, and the CSV keys its rows by position, so no id can collide with "band" or break a row.
  std::string series;
  for (std::size_t i = 0; i < e.repetitions.size(); ++i) {
    const Repetition& r = e.repetitions[i];
    if (!r.has_curve()) continue;
    const std::string key = "repetition_" + std::to_string(i + 1);
    for (std::size_t k = 0; k < r.force_N.size(); ++k) {
      std::snprintf(row, sizeof row, "%s,%.4f,%.4f,,\n", key.c_str(), units::m_to_mm(r.compression_m[k]), units::N_to_kN(r.force_N[k]));
      figure.csv += row;
    }
    char bg[48];
    std::snprintf(bg, sizeof bg, " (Bg %.2f %%)", r.bg_percent.value_or(NAN));
    series += ", \\\n  '' using 2:(strcol(1) eq '" + key + "' ? $3 : NaN) with lines lw 1 title " + gnuplot_string(r.id + bg);
  }
  figure.script_body = "set title " + gnuplot_string(e.id + ": measured repetitions and their band (compliance-corrected)") + " noenhanced\n"
                       "set xlabel 'compression u_z (mm)'\nset ylabel 'P_z (kN)'\nset key left top\n"
                       "plot " + gnuplot_string(figure.name + ".csv") + " using 2:(strcol(1) eq 'band' ? $4 : NaN):(strcol(1) eq 'band' ? $5 : NaN) "
                       "with filledcurves fs transparent solid 0.25 lc rgb '#4060a0' title 'min-max band', \\\n"
                       "  '' using 2:(strcol(1) eq 'band' ? $3 : NaN) with lines lw 2 lc rgb '#203060' title 'mean'" + series + "\n";
  draw(figure, png.parent_path().empty() ? std::filesystem::path(".") : png.parent_path());
}

void show(const ShowOptions& o) {
  const Experiment e = load_experiment_and_warn(o.experiment, o.root);
  const MeasuredBand band = measured_band(e);
  if (o.json) {
    nlohmann::ordered_json reps = nlohmann::ordered_json::array();
    for (const Repetition& r : e.repetitions)
      reps.push_back({{"id", r.id},
                      {"bg_percent", r.bg_percent ? nlohmann::ordered_json(*r.bg_percent) : nlohmann::ordered_json(nullptr)},
                      {"peak_force_kN", units::N_to_kN(r.peak_force_N())},
                      {"max_compression_mm", units::m_to_mm(r.compression_at_peak_m())},
                      {"specimen_mass_g", r.specimen_mass_g.value_or(e.mass_g)},
                      {"initial_porosity", r.initial_porosity ? nlohmann::ordered_json(*r.initial_porosity) : nlohmann::ordered_json(nullptr)},
                      {"samples", r.force_N.size()}});
    nlohmann::ordered_json band_json = nlohmann::ordered_json::array();
    for (const BandPoint& p : band.points)
      band_json.push_back({{"compression_mm", units::m_to_mm(p.compression_m)}, {"mean_kN", units::N_to_kN(p.mean_force_N)},
                           {"min_kN", units::N_to_kN(p.min_force_N)}, {"max_kN", units::N_to_kN(p.max_force_N)},
                           {"stddev_kN", units::N_to_kN(p.stddev_force_N)}, {"count", p.count}});
    const nlohmann::ordered_json out = {
        {"id", e.id}, {"description", e.description}, {"provenance", e.provenance_kind}, {"gradation", gradation_text(e)},
        {"mass_g", e.mass_g}, {"pmax_kN", e.pmax_kN}, {"machine_compliance_mm_per_N", e.machine_compliance_mm_per_N},
        {"repetitions", reps},
        {"bg", {{"count", band.bg.count}, {"mean_percent", band.bg.mean_percent}, {"min_percent", band.bg.min_percent},
                {"max_percent", band.bg.max_percent}, {"stddev_percent", band.bg.stddev_percent}}},
        {"band", band_json}};
    nlohmann::ordered_json with_deviation = out;
    const auto deviation = repetitions_deviation(e);
    with_deviation["curve_deviation_from_mean_percent"] = deviation ? nlohmann::ordered_json(100.0 * deviation->median) : nlohmann::ordered_json(nullptr);
    std::cout << with_deviation.dump(2) << "\n";
  } else {
    std::printf("%s: %s\n  provenance %s; %s; %.1f g; Pmax %.1f kN; machine compliance %.3g mm/N\n", e.id.c_str(),
                printable(e.description).c_str(), printable(e.provenance_kind).c_str(), gradation_text(e).c_str(), e.mass_g, e.pmax_kN,
                e.machine_compliance_mm_per_N);
    if (e.repetitions.empty()) std::printf("  no repetitions: a definition to simulate, not data to fit\n");
    else std::printf("\n  %-6s %9s %9s %8s %9s %13s %8s\n", "rep", "mass g", "porosity", "Bg %", "peak kN", "u at peak mm", "rows");
    for (const Repetition& r : e.repetitions)
      std::printf("  %-6s %9.1f %9s %8s %9.2f %13.3f %8zu\n", printable(r.id).c_str(), r.specimen_mass_g.value_or(e.mass_g),
                  r.initial_porosity ? std::to_string(*r.initial_porosity).substr(0, 5).c_str() : "-",
                  r.bg_percent ? std::to_string(*r.bg_percent).substr(0, 5).c_str() : "-", units::N_to_kN(r.peak_force_N()),
                  units::m_to_mm(r.compression_at_peak_m()), r.force_N.size());
    if (band.bg.count > 0)
      std::printf("  Bg: mean %.3f %%, min %.3f, max %.3f, standard deviation %.3f (%zu repetitions)\n", band.bg.mean_percent,
                  band.bg.min_percent, band.bg.max_percent, band.bg.stddev_percent, band.bg.count);
    if (const auto deviation = repetitions_deviation(e))
      std::printf("  curves: the softest and stiffest deviate from the mean curve by up to %.1f %% above 20 %% of Pmax%s\n",
                  100.0 * deviation->median, deviation->triples > 1 ? " (median over every three repetitions)" : "");
    if (!band.points.empty()) {
      std::printf("\n  %14s %9s %9s %9s %9s %5s\n", "compression mm", "mean kN", "min kN", "max kN", "sd kN", "reps");
      const std::size_t stride = std::max<std::size_t>(1, band.points.size() / 8);
      for (std::size_t k = 0; k < band.points.size(); k += stride) {
        const BandPoint& p = band.points[k];
        std::printf("  %14.2f %9.2f %9.2f %9.2f %9.3f %5zu\n", units::m_to_mm(p.compression_m), units::N_to_kN(p.mean_force_N),
                    units::N_to_kN(p.min_force_N), units::N_to_kN(p.max_force_N), units::N_to_kN(p.stddev_force_N), p.count);
      }
    }
  }
  if (!o.plot.empty()) {
    if (band.points.empty()) throw std::invalid_argument("--plot: " + e.id + " has no measured curves to draw");
    draw_band(e, band, o.plot);
    if (!o.json) std::printf("\n  plot: %s (with its .csv and .gp)\n", o.plot.c_str());
  }
}

}  // namespace

void add_experiments_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("experiments", "List and inspect experiment folders (DATA.md form)");
  cmd->require_subcommand(1);
  auto lo = std::make_shared<ListOptions>();
  CLI::App* list_cmd = cmd->add_subcommand("list", "id, gradation, Pmax, repetitions and provenance of every experiment");
  list_cmd->add_option("--experiments-root", lo->root, "folder of experiment folders")->capture_default_str();
  list_cmd->add_flag("--json", lo->json, "print a JSON array");
  list_cmd->callback([lo] { list(*lo); });
  auto so = std::make_shared<ShowOptions>();
  CLI::App* show_cmd = cmd->add_subcommand("show", "repetitions, Bg and the measured band of one experiment");
  show_cmd->add_option("experiment", so->experiment, "experiment id under experiments/, or a folder")->required();
  show_cmd->add_option("--experiments-root", so->root, "where experiment ids are looked up")->capture_default_str();
  show_cmd->add_option("--plot", so->plot, "draw the repetitions and their band to this PNG (CSV and gnuplot script beside it)");
  show_cmd->add_flag("--json", so->json, "print one JSON object");
  show_cmd->callback([so] { show(*so); });
}

}  // namespace ugm::apps
