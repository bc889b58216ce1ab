// `ugmcalib synth`: a synthetic measured dataset in the form of DATA.md, made by the simulator as a
// stand-in laboratory (calib/synthetic_lab.hpp), or rebuilt from a dataset's own provenance.

#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "apps/experiment_loading.hpp"
#include "apps/model_options.hpp"
#include "calib/synthetic_lab.hpp"

namespace ugm::apps {

namespace {

struct SynthOptions {
  std::string experiment;
  std::string regenerate;
  std::string experiments_root = "experiments";
  std::string out;
  int repetitions = 3;
  std::vector<std::uint64_t> packing_seeds, strength_seeds;
  SynthSpec spec = default_synth_spec(3);
  bool quiet = false;
  bool current_preparation = false;
};

void run(SynthOptions o) {
  SynthSpec spec;
  Experiment definition;
  if (!o.regenerate.empty()) {
    definition = load_experiment_and_warn(o.regenerate, o.experiments_root);
    spec = synth_spec_from_provenance(definition);
    // A dataset made before issue 14 records no preparation and regenerates from packing-v2's
    // single pour, bit for bit; this rebuilds it from today's specimens instead.
    if (o.current_preparation) spec.run.preparation = o.spec.run.preparation;
    spec.run.cache_dir = o.spec.run.cache_dir;
    spec.run.threads = o.spec.run.threads;
  } else {
    if (o.experiment.empty()) throw std::invalid_argument("synth: give --experiment ID (a definition to simulate) or --regenerate DATASET");
    if (o.repetitions < 1) throw std::invalid_argument("synth: --repetitions " + std::to_string(o.repetitions) + "; expected at least 1");
    definition = load_experiment_and_warn(o.experiment, o.experiments_root);
    spec = o.spec;
    const SynthSpec seeds = default_synth_spec(o.repetitions);
    spec.packing_seeds = o.packing_seeds.empty() ? seeds.packing_seeds : o.packing_seeds;
    spec.strength_seeds = o.strength_seeds.empty() ? seeds.strength_seeds : o.strength_seeds;
    if (spec.packing_seeds.size() != spec.strength_seeds.size())
      throw std::invalid_argument("synth: " + std::to_string(spec.packing_seeds.size()) + " packing seeds but " +
                                  std::to_string(spec.strength_seeds.size()) + " strength seeds; expected as many of each");
  }
  spec.parameters.validate();  // before any work
  SimulationHooks hooks;
  if (!o.quiet) {
    const auto start = std::chrono::steady_clock::now();
    hooks.message = [](const std::string& line) { std::cerr << "\n" << line << "\n"; };
    hooks.progress = progress_printer(start);
  }
  synthesise(definition, spec, o.out, hooks);
  if (!o.quiet) std::cerr << "\n";
  std::cout << "wrote " << o.out << "/experiment.json and " << spec.packing_seeds.size() << " curve files\n";
}

}  // namespace

void add_synth_command(CLI::App& app) {
  auto o = std::make_shared<SynthOptions>();
  CLI::App* cmd = app.add_subcommand("synth", "Make a synthetic measured dataset (DATA.md form) with the simulator as a stand-in lab");
  auto* source = cmd->add_option("--experiment", o->experiment, "experiment definition to simulate (id under experiments/ or a folder)");
  cmd->add_option("--regenerate", o->regenerate, "rebuild a synthetic dataset from its own provenance")->excludes(source);
  cmd->add_option("--experiments-root", o->experiments_root, "where experiment ids are looked up")->capture_default_str();
  cmd->add_option("--out", o->out, "dataset folder to write (replaced whole once complete)")->required();
  cmd->add_option("--repetitions", o->repetitions, "repetitions, each its own specimen")->capture_default_str();
  cmd->add_option("--packing-seeds", o->packing_seeds, "packing seed per repetition (default 101, 102, ...)")->delimiter(',');
  cmd->add_option("--strength-seeds", o->strength_seeds, "strength seed per repetition (default 201, 202, ...)")->delimiter(',');
  add_model_parameter_options(*cmd, o->spec.parameters);
  LabModel& lab = o->spec.lab;
  cmd->add_option("--noise-seed", lab.noise_seed, "seed of the laboratory's noise, sampling and sieving loss")->capture_default_str();
  cmd->add_option("--load-cell-noise-kN", lab.load_cell_noise_kN, "standard deviation of the load-cell noise")->capture_default_str();
  cmd->add_option("--sample-step-mm", lab.mean_sample_step_mm, "mean piston travel between logged rows")->capture_default_str();
  cmd->add_option("--balance-resolution-g", lab.balance_resolution_g, "rounding of the sieve masses")->capture_default_str();
  cmd->add_option("--sieving-loss-max-percent", lab.sieving_loss_max_percent, "largest share of the mass lost in sieving")->capture_default_str();
  cmd->add_option("--mass-spread-g", lab.mass_spread_g, "specimen masses are nominal +- this")->capture_default_str();
  add_preparation_options(*cmd, o->spec.run.preparation);
  add_target_inertial_number_option(*cmd, o->spec.run.target_inertial_number);
  cmd->add_flag("--current-preparation", o->current_preparation,
                "with --regenerate: prepare the specimens as the options above say (default: this build's), not as the provenance records");
  add_threads_option(*cmd, o->spec.run.threads, "OpenMP threads (default: all)");
  cmd->add_option("--cache", o->spec.run.cache_dir, "packing cache folder")->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  cmd->callback([o] { run(*o); });
}

}  // namespace ugm::apps
