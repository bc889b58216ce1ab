// `ugmcalib simulate`: one confined compression test, from an experiment definition.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "apps/commands.hpp"
#include "apps/experiment_loading.hpp"
#include "apps/model_options.hpp"
#include "apps/run_outputs.hpp"
#include "calib/calibration.hpp"
#include "calib/recorded_simulation.hpp"
#include "io/simulation.hpp"
#include "core/number_text.hpp"
#include "core/units.hpp"
#include "io/vtk_snapshot.hpp"

namespace ugm::apps {

namespace {

struct SimulateOptions {
  std::string experiment;
  std::string experiments_root = "experiments";
  ModelParameters parameters;
  RunOptions run;
  double speed_mm_per_s = 0.0;
  std::string out;
  bool vtk = false;
  bool json = false;
  bool quiet = false;
  std::string db;
  bool fresh = false;
  std::string params;
};

void run(SimulateOptions o) {
  const Experiment experiment = load_experiment_and_warn(o.experiment, o.experiments_root);
  if (!o.params.empty()) o.parameters = parameters_from_fit_file(o.params);
  o.parameters.validate();  // before any work
  if (o.speed_mm_per_s > 0.0) o.run.speed_mm_per_s = o.speed_mm_per_s;
  check_run_options(o.run);  // before the database: a bad option leaves no row
  const std::filesystem::path out_dir = o.out;
  if (!o.out.empty()) std::filesystem::create_directories(out_dir);

  SimulationHooks hooks;
  const auto start = std::chrono::steady_clock::now();
  if (!o.quiet) {
    hooks.message = [](const std::string& line) { std::cerr << line << "\n"; };
    hooks.progress = progress_printer(start);
  }
  if (o.vtk) {
    if (o.out.empty()) throw std::invalid_argument("--vtk needs --out DIR for the snapshot files");
    hooks.snapshot = [out_dir](const std::string& stage, const DemSystem& system, double) {
      write_vtk_snapshot(out_dir / ("snapshot_" + stage + ".vtp"), system);
    };
  }
  if (!o.quiet)
    std::cerr << "simulating " << experiment.id << " (packing seed " << o.run.packing_seed << ", strength seed "
              << o.run.strength_seed << ")\n";
  RunDatabase db(default_run_database_path(o.db));
  // Snapshots exist only while simulating: --vtk always simulates.
  const RecordedRun recorded = simulate_recorded(db, experiment, o.parameters, o.run, hooks, o.fresh || o.vtk);
  const RunResult& result = recorded.result;
  if (!o.quiet) {
    if (recorded.reused)
      std::cerr << "reused run " << recorded.run_id << " from " << db.file().string()
                << " (same experiment definition, parameters, seeds and physics; --fresh simulates again)\n";
    else
      std::cerr << "\nrecorded as run " << recorded.run_id << " in " << db.file().string() << "\n";
  }

  nlohmann::ordered_json summary = result.summary_json();
  summary["run_id"] = recorded.run_id;
  summary["reused"] = recorded.reused;  // wall_s is then the recorded simulation's
  if (!o.out.empty()) write_run_outputs(out_dir, result);
  if (o.json) {
    std::cout << summary.dump() << "\n";
  } else {
    std::printf("%s: %zu particles, porosity %.4f, Bg %.3f %%, %zu fractured, peak %.2f kN at %.3f mm, max I %.2e, "
                "%llu steps of %.3g s, %.1f s, %.3g particle-steps/s\n",
                experiment.id.c_str(), result.n_particles, result.porosity, result.bg_percent, result.n_fractured,
                result.compression.peak_force_N / 1e3, units::m_to_mm(result.compression.compression_at_peak_m),
                result.compression.max_inertial_number, static_cast<unsigned long long>(result.compression.steps),
                result.compression.time_step_s, result.wall_s, result.particle_steps_per_s);
  }
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate one confined compression test of an experiment");
  cmd->add_option("--experiment", o->experiment, "experiment id under experiments/, or a path to an experiment folder")->required();
  cmd->add_option("--experiments-root", o->experiments_root, "where experiment ids are looked up")->capture_default_str();
  add_model_parameter_options(*cmd, o->parameters);
  cmd->add_option("--packing-seed", o->run.packing_seed, "seed of sizes and positions")->capture_default_str();
  cmd->add_option("--strength-seed", o->run.strength_seed, "seed of the particle strengths")->capture_default_str();
  add_speed_option(*cmd, o->speed_mm_per_s,
                   "fixed head speed; default: controlled so the inertial number stays near " + number_text(ugm::default_target_inertial_number));
  cmd->add_option("--time-step-safety", o->run.time_step_safety, "time step / critical time step")->capture_default_str();
  add_threads_option(*cmd, o->run.threads, "OpenMP threads (default: all)");
  add_preparation_options(*cmd, o->run.preparation);
  add_target_inertial_number_option(*cmd, o->run.target_inertial_number);
  cmd->add_option("--cache", o->run.cache_dir, "packing cache folder")->capture_default_str();
  cmd->add_option("--out", o->out, "folder for curve.csv, fractures.csv, summary.json (and snapshots)");
  cmd->add_flag("--vtk", o->vtk, "write ParaView snapshots (.vtp) at the preload, each quarter of Pmax, the peak and the end");
  cmd->add_flag("--json", o->json, "print the summary as one JSON object on stdout");
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  cmd->add_option("--db", o->db, "run database (default: $UGMCALIB_DB, else ugmcalib-runs.sqlite here)");
  cmd->add_flag("--fresh", o->fresh, "simulate even when the database holds the same run");
  cmd->add_option("--params", o->params, "take the model parameters from a fit result file (fit_*.json); overrides the options above");
  cmd->callback([o] { run(*o); });
}

}  // namespace ugm::apps
