// `ugmcalib prepare`: prepare (or find in the cache) the specimen of an experiment for a packing
// seed, without loading it, and say what it is like: porosity, the top, contacts, hand-over speed.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "apps/experiment_loading.hpp"
#include "apps/model_options.hpp"
#include "core/packing_descriptors.hpp"
#include "io/packing_store.hpp"
#include "io/simulation.hpp"
#include "core/units.hpp"

namespace ugm::apps {

namespace {

struct PrepareOptions {
  std::string experiment, experiments_root = "experiments";
  ModelParameters parameters;  // mu, mu_wall and nu enter the packing
  RunOptions run;
  bool json = false, quiet = false;
};

void run(const PrepareOptions& o) {
  const Experiment experiment = load_experiment_and_warn(o.experiment, o.experiments_root);
  o.parameters.validate();
  check_run_options(o.run);
  if (o.run.threads > 0) omp_set_num_threads(o.run.threads);
  const SpecimenSpec spec = specimen_for(experiment, o.parameters, o.run.packing_seed, o.run.preparation);
  const CachedPacking cached = obtain_packing(spec, o.run.cache_dir, o.quiet ? ProgressSink{} : [](const std::string& line) {
    std::cerr << line << "\n";
  });
  const Packing& p = cached.packing;
  const PackingDescriptors d = describe_packing(p);
  const nlohmann::ordered_json j = {{"experiment", experiment.id},
                                    {"packing_seed", o.run.packing_seed},
                                    {"packing_key", packing_key(spec)},
                                    {"file", cached.file.string()},
                                    {"from_cache", cached.from_cache},
                                    {"generator", p.generator_version},
                                    {"preparation", preparation_json(spec.preparation)},
                                    {"n_particles", p.radius_m.size()},
                                    {"target_porosity", spec.target_porosity},
                                    {"porosity", p.porosity},
                                    {"top_mm", units::m_to_mm(p.top_m)},
                                    {"median_surface_mm", units::m_to_mm(d.median_surface_m)},
                                    {"top_protrusion_mm", units::m_to_mm(d.top_protrusion_m)},
                                    {"coordination_number", d.coordination_number},
                                    {"handover_rms_speed_mm_per_s", units::m_to_mm(p.handover_rms_speed_m_per_s)},
                                    {"deposition_friction", p.deposition_friction},
                                    {"attempts", p.attempts},
                                    {"wall_s", p.wall_s}};
  if (o.json) {
    std::cout << j.dump() << "\n";
    return;
  }
  std::printf("%s, packing seed %llu (%s%s): %zu particles, porosity %.4f (target %.4f) to the top at %.2f mm; top %.2f mm above the "
              "median surface; %.2f contacts per particle; handed over at %.3g mm/s; mu_dep %.4f after %d depositions, %.1f s\n%s\n",
              experiment.id.c_str(), static_cast<unsigned long long>(o.run.packing_seed), p.generator_version.c_str(),
              cached.from_cache ? ", from the cache" : "", p.radius_m.size(), p.porosity, spec.target_porosity, units::m_to_mm(p.top_m),
              units::m_to_mm(d.top_protrusion_m), d.coordination_number, units::m_to_mm(p.handover_rms_speed_m_per_s), p.deposition_friction,
              p.attempts, p.wall_s, cached.file.string().c_str());
}

}  // namespace

void add_prepare_command(CLI::App& app) {
  auto o = std::make_shared<PrepareOptions>();
  CLI::App* cmd = app.add_subcommand("prepare", "Prepare an experiment's specimen for a packing seed (cached) and describe it");
  cmd->add_option("--experiment", o->experiment, "experiment id under experiments/, or a folder")->required();
  cmd->add_option("--experiments-root", o->experiments_root, "where experiment ids are looked up")->capture_default_str();
  cmd->add_option("--packing-seed", o->run.packing_seed, "seed of sizes and positions")->capture_default_str();
  add_model_parameter_option(*cmd, o->parameters, "mu", "particle-particle friction restored after deposition");
  add_model_parameter_option(*cmd, o->parameters, "mu_wall", "particle-wall friction restored after deposition");
  add_preparation_options(*cmd, o->run.preparation);
  add_threads_option(*cmd, o->run.threads, "OpenMP threads (default: all)");
  cmd->add_option("--cache", o->run.cache_dir, "packing cache folder")->capture_default_str();
  cmd->add_flag("--json", o->json, "print the description as one JSON object on stdout");
  cmd->add_flag("--quiet", o->quiet, "no progress on stderr");
  cmd->callback([o] { run(*o); });
}

}  // namespace ugm::apps
