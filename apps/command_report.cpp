// `ugmcalib report simulations`: runs the paper's four experiments once with the defaults and writes
// results/simulations.md with their curves, Bg values and a comparison with MODEL.md §10.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "apps/commands.hpp"
#include "apps/experiment_loading.hpp"
#include "apps/gnuplot_figure.hpp"
#include "apps/reproduction_figures.hpp"
#include "apps/run_outputs.hpp"
#include "calib/paper_findings.hpp"
#include "io/atomic_file.hpp"
#include "core/build_version.hpp"
#include "io/simulation.hpp"
#include "core/units.hpp"

namespace ugm::apps {

namespace {

struct ReportOptions {
  std::vector<std::string> experiments = {"single_20kN", "single_35kN", "dense_35kN", "dense_50kN"};
  std::string experiments_root = "experiments";
  std::string out = "results";
  RunOptions run;
};

void run(const ReportOptions& o) {
  const std::filesystem::path out = o.out;
  std::map<std::string, RunResult> results;
  std::map<std::string, double> specimen_height_mm;
  for (const std::string& id : o.experiments) {
    const Experiment experiment = load_experiment_and_warn(id, o.experiments_root);
    std::cerr << "simulating " << id << "\n";
    SimulationHooks hooks;
    hooks.message = [](const std::string& line) { std::cerr << line << "\n"; };
    hooks.progress = [](double fraction, const std::string& state) {
      std::fprintf(stderr, "\r[%5.1f%%] %s   ", 100 * fraction, state.c_str());
    };
    RunResult r = simulate(experiment, ModelParameters{}, o.run, hooks);
    std::cerr << "\n";
    write_run_outputs(out / ("simulate_" + experiment.id), r);  // the loaded id is a safe file name; the argument may be a path
    specimen_height_mm[id] = units::m_to_mm(r.compression.preload_head_z_m);
    results.emplace(id, std::move(r));
  }

  // One figure with every curve: a column pair per experiment, padded with empty cells.
  std::ostringstream csv;
  std::size_t rows = 0;
  for (const auto& id : o.experiments) {
    csv << (csv.tellp() > 0 ? "," : "") << "compression_mm_" << id << ",force_kN_" << id;
    rows = std::max(rows, results.at(id).compression.curve.size());
  }
  csv << "\n";
  for (std::size_t k = 0; k < rows; ++k) {
    for (std::size_t e = 0; e < o.experiments.size(); ++e) {
      const auto& curve = results.at(o.experiments[e]).compression.curve;
      if (e > 0) csv << ",";
      if (k < curve.size()) csv << units::m_to_mm(curve[k].compression_m) << "," << curve[k].force_N / 1e3;
      else csv << ",";
    }
    csv << "\n";
  }
  std::string plot = "set title 'The four experiments, paper parameters, seed 1' noenhanced\n"
                     "set xlabel 'compression u_z (mm)'\nset ylabel 'head force P_z (kN)'\nset key left top\nplot ";
  for (std::size_t e = 0; e < o.experiments.size(); ++e)
    plot += std::string(e ? ", " : "") + "'all_curves.csv' using " + std::to_string(2 * e + 1) + ":" +
            std::to_string(2 * e + 2) + " with lines lw 2 title " + gnuplot_string(o.experiments[e]);
  plot += "\n";
  draw({"all_curves", csv.str(), plot}, out);

  std::ostringstream md;
  md << "# The four experiments simulated with the paper's parameters\n\n"
     << "Made by `ugmcalib report simulations` (build " << build_version() << "), packing seed "
     << o.run.packing_seed << ", strength seed " << o.run.strength_seed
     << "; E 45 GPa, sigma_w 300 MPa, Cw 0.3, m 3.87, mu 0.7, mu_wall 0.7, nu 0.15. One seed each: the "
        "seed scatter is the subject of the validation issue. Per-run files: `simulate_<id>/` (curve.csv, "
        "fractures.csv, summary.json, curve.png).\n\n![curves](all_curves.png)\n\n"
     << "| experiment | particles | porosity (0.9 R) | mu_dep | Bg % | fractured | peak kN | u at Pmax mm | largest jump kN | max I after preload | dt s | steps | loading wall s | particle-steps/s |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& id : o.experiments) {
    const RunResult& r = results.at(id);
    md << "| " << id << " | " << r.n_particles << " | " << fmt("%.4f", r.porosity) << " | "
       << fmt("%.3f", r.deposition_friction) << " | " << fmt("%.2f", r.bg_percent) << " | " << r.n_fractured << " | "
       << fmt("%.2f", r.compression.peak_force_N / 1e3) << " | " << fmt("%.2f", 1e3 * r.compression.compression_at_peak_m)
       << " | " << fmt("%.2f", largest_load_drop_kN(r.compression)) << " | " << fmt("%.2e", r.compression.max_inertial_number) << " | "
       << fmt("%.3g", r.compression.time_step_s) << " | " << r.compression.steps << " | " << fmt("%.1f", r.wall_s)
       << " | " << fmt("%.3g", r.particle_steps_per_s) << " |\n";
  }

  auto bg = [&](const std::string& id) { return results.count(id) ? results.at(id).bg_percent : double(NAN); };
  auto top_share = [&](const std::string& id) {
    // Share of fractures in the upper half of the specimen (height at the preload).
    const RunResult& r = results.at(id);
    if (r.fractures.empty()) return double(NAN);
    int upper = 0;
    for (const auto& f : r.fractures) upper += f.z_mm > 0.5 * specimen_height_mm.at(id);
    return 100.0 * upper / static_cast<double>(r.fractures.size());
  };
  auto coarse_share = [&](const std::string& id) {
    // Share of fractured volume from the 11.2-16 mm fraction.
    const RunResult& r = results.at(id);
    double all = 0.0, coarse = 0.0;
    for (const auto& f : r.fractures) {
      const double v = std::pow(f.diameter_mm, 3);
      all += v;
      if (f.diameter_mm >= 11.2) coarse += v;
    }
    return all > 0 ? 100.0 * coarse / all : double(NAN);
  };
  md << "\n## Against MODEL.md §10 (one seed: indicative only)\n\n| finding of the paper | here | holds? |\n|---|---|---|\n";
  const bool have_all = results.size() == 4;
  if (have_all) {
    const double single_ratio = bg("single_35kN") / bg("single_20kN");
    const double dense_ratio = bg("dense_50kN") / bg("dense_35kN");
    md << "| Bg roughly doubles when Pmax rises by 15 kN | single 20->35 kN: x" << fmt("%.2f", single_ratio)
       << "; dense 35->50 kN: x" << fmt("%.2f", dense_ratio) << " | "
       << ((single_ratio > 1.4 && single_ratio < 3 && dense_ratio > 1.4 && dense_ratio < 3) ? "yes" : "no") << " |\n";
    md << "| dense breaks much less than single size (35 kN) | Bg " << fmt("%.2f", bg("dense_35kN")) << " % vs "
       << fmt("%.2f", bg("single_35kN")) << " % | " << (bg("dense_35kN") < 0.7 * bg("single_35kN") ? "yes" : "no") << " |\n";
    md << "| jumps about 4 kN for single size, much smaller for dense | largest drop single_35kN "
       << fmt("%.2f", largest_load_drop_kN(results.at("single_35kN").compression)) << " kN, dense_35kN "
       << fmt("%.2f", largest_load_drop_kN(results.at("dense_35kN").compression)) << " kN | "
       << (largest_load_drop_kN(results.at("dense_35kN").compression) < largest_load_drop_kN(results.at("single_35kN").compression) ? "yes" : "no") << " |\n";
    md << "| fractured particles mostly near the top | upper half of the specimen: single_35kN "
       << fmt("%.0f", top_share("single_35kN")) << " %, dense_50kN " << fmt("%.0f", top_share("dense_50kN")) << " % | "
       << (top_share("single_35kN") > 50 && top_share("dense_50kN") > 50 ? "yes" : "no") << " |\n";
    md << "| dense: most broken volume from the 11.2-16 mm fraction | dense_50kN " << fmt("%.0f", coarse_share("dense_50kN"))
       << " % of the fractured volume | " << (coarse_share("dense_50kN") > 50 ? "yes" : "no") << " |\n";
  }
  double max_i = 0.0;
  for (const auto& [id, r] : results) max_i = std::max(max_i, r.compression.max_inertial_number);
  md << "| quasi-static: I < 1e-3 (the paper: below 2e-5 at 1 mm/s) | largest I after the preload " << fmt("%.2e", max_i)
     << " (head speed controlled to I = " << fmt("%.2g", ugm::default_target_inertial_number) << ") | " << (max_i < 1e-3 ? "yes (I < 1e-3)" : "no") << " |\n";
  md << "\nThe Bg of a single seed scatters by about a percentage point between seeds for single size "
        "(see the seed-scatter study of issue 7); the paper's \"within 0.5 percentage points\" and \"within about "
        "10 %\" comparisons need measured data (issue 4) and are made there.\n";
  write_file_atomically(out / "simulations.md", md.str());
  std::cerr << "wrote " << (out / "simulations.md").string() << "\n";
}

}  // namespace

void add_report_command(CLI::App& app, RunFarm* farm) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* report = app.add_subcommand("report", "Reports made from simulations");
  report->require_subcommand(1);
  CLI::App* sims = report->add_subcommand("simulations", "Run the paper's four experiments once and write results/simulations.md");
  sims->add_option("--experiment", o->experiments, "experiments to run (repeatable)")->capture_default_str();
  sims->add_option("--experiments-root", o->experiments_root, "where experiment ids are looked up")->capture_default_str();
  sims->add_option("--out", o->out, "report folder")->capture_default_str();
  sims->add_option("--packing-seed", o->run.packing_seed, "seed of sizes and positions")->capture_default_str();
  sims->add_option("--strength-seed", o->run.strength_seed, "seed of the particle strengths")->capture_default_str();
  sims->add_option("--cache", o->run.cache_dir, "packing cache folder")->capture_default_str();
  sims->callback([o] { run(*o); });
  add_reproduction_report(*report, farm);
}

}  // namespace ugm::apps
