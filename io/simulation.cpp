#include "io/simulation.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "core/fragment_model.hpp"
#include "core/model_registry.hpp"
#include "core/number_text.hpp"
#include "io/content_hash.hpp"
#include "io/packing_store.hpp"
#include "core/physics_version.hpp"
#include "core/porosity.hpp"
#include "core/seeded_random.hpp"
#include "core/sieve_analysis.hpp"
#include "core/units.hpp"
#include "core/weibull_failure.hpp"

namespace ugm {

namespace {
void require_option(bool ok, const std::string& option, double value, const std::string& expected) {
  if (!ok) throw std::invalid_argument(option + " " + number_text(value) + ": expected " + expected);
}
}  // namespace

void RunOptions::validate() const {
  if (speed_mm_per_s)
    require_option(std::isfinite(*speed_mm_per_s) && *speed_mm_per_s > 0.0 && *speed_mm_per_s <= max_head_speed_mm_per_s, "--speed-mm-per-s",
                   *speed_mm_per_s, "a head speed in (0, " + number_text(max_head_speed_mm_per_s) + "] mm/s");
  require_option(time_step_safety > 0.0 && time_step_safety <= 1.0, "--time-step-safety", time_step_safety,
                 "a fraction of the critical time step in (0, 1]");
  // The control overshoots its target by up to ~1.5x (loading_protocol.hpp): a target above 0.8 of
  // the limit would fail the rate check by design.
  require_option(std::isfinite(target_inertial_number) && target_inertial_number > 0.0 &&
                     target_inertial_number <= max_target_inertial_number,
                 "--target-inertial-number", target_inertial_number, "an inertial number in (0, " + number_text(max_target_inertial_number) + "]");
  require_option(record_every_mm > 0.0 && record_every_mm <= 10.0, "record_every_mm", record_every_mm, "a spacing in (0, 10] mm");
  require_option(threads >= 0, "--threads", threads, "at least 1 thread (0: OpenMP's default)");
  preparation.validate();
}

std::string simulation_key(const Experiment& e, const ModelParameters& parameters, const RunOptions& options) {
  nlohmann::ordered_json j = {
      {"physics_version", physics_version},
      {"packing", packing_key(specimen_for(e, parameters, options.packing_seed, options.preparation))},
      {"preload_kN", e.preload_kN},
      {"pmax_kN", e.pmax_kN},
      {"sieves_mm", e.sieves_mm},
      {"parameters", parameters_json(parameters.for_simulation())},
      {"strength_seed", options.strength_seed},
      {"speed_mm_per_s", options.speed_mm_per_s ? nlohmann::ordered_json(*options.speed_mm_per_s) : nlohmann::ordered_json(nullptr)},
      {"time_step_safety", options.time_step_safety},
      {"record_every_mm", options.record_every_mm}};
  if (!options.speed_mm_per_s && !options.default_speed_control()) j["target_inertial_number"] = options.target_inertial_number;
  return sha256_hex(j.dump());
}

SpecimenSpec specimen_for(const Experiment& e, const ModelParameters& parameters, std::uint64_t packing_seed,
                          const PreparationSpec& preparation) {
  SpecimenSpec spec;
  spec.sizes = EqualSpheres{units::mm_to_m(e.dem.diameter_mm)};
  spec.solid_mass_kg = units::g_to_kg(e.mass_g);
  spec.preparation = preparation;
  if (e.dem.kind == DemRepresentation::Kind::gradation) {
    std::vector<double> sieves_m, passing;
    for (double s : e.gradation_sieves_mm) sieves_m.push_back(units::mm_to_m(s));
    for (double q : e.gradation_passing_percent) passing.push_back(q / 100.0);
    spec.sizes = VolumeGradation::sieve_table(sieves_m, passing);
  }
  spec.density_kg_m3 = e.density_kg_m3;
  spec.mould_radius_m = units::mm_to_m(e.mould_inner_diameter_mm) / 2.0;
  spec.target_porosity = e.target_porosity();
  spec.packing_seed = packing_seed;
  spec.friction = parameters.value("mu");
  spec.wall_friction = parameters.value("mu_wall");
  spec.poisson_ratio = parameters.value("nu");
  return spec;
}

RunResult simulate(const Experiment& experiment, const ModelParameters& parameters, const RunOptions& options,
                   const SimulationHooks& hooks) {
  parameters.validate();
  options.validate();
  if (options.threads > 0) omp_set_num_threads(options.threads);
  RunResult result;
  result.experiment_id = experiment.id;
  result.parameters = parameters;
  result.options = options;
  result.threads = options.threads > 0 ? options.threads : omp_get_max_threads();

  const SpecimenSpec spec = specimen_for(experiment, parameters, options.packing_seed, options.preparation);
  const CachedPacking cached = obtain_packing(spec, options.cache_dir, hooks.message);
  const Packing& packing = cached.packing;
  result.n_particles = packing.radius_m.size();
  result.porosity = packing.porosity;
  result.deposition_friction = packing.deposition_friction;
  result.packing_from_cache = cached.from_cache;
  result.packing_wall_s = packing.wall_s;

  const double modulus = units::GPa_to_Pa(parameters.value("E_GPa"));
  Particles particles;
  for (std::size_t i = 0; i < packing.radius_m.size(); ++i) {
    const double r = packing.radius_m[i];
    particles.add(packing.x_m[i], packing.y_m[i], packing.z_m[i], r, spec.density_kg_m3 * 4.0 / 3.0 * M_PI * r * r * r,
                  modulus);
  }
  const double solid_within_region_m3 = measure_porosity(particles, spec.mould_radius_m, 0.9).solid_volume_m3;
  MaterialParameters material;
  material.poisson_ratio = parameters.value("nu");
  material.friction = parameters.value("mu");
  material.wall_friction = parameters.value("mu_wall");
  Mould mould{spec.mould_radius_m, 1e9, 0.0, false};
  const double d_min = 2.0 * *std::min_element(packing.radius_m.begin(), packing.radius_m.end());
  DemSystem system(std::move(particles), material, mould, creeping_skin_m(d_min));

  const ModelRegistry& registry = builtin_model_registry();
  const auto failure = registry.make_failure_law(parameters.failure, parameters.values_of(ModelRole::failure));
  const auto weakening = registry.make_weakening(parameters.weakening, parameters.values_of(ModelRole::weakening));
  const auto fragments = registry.make_fragment_model(parameters.fragments, parameters.values_of(ModelRole::fragments));
  SeededRandom strength(options.strength_seed);
  // One quantile per particle per fracture it may undergo, the first ones as always.
  std::vector<double> quantiles(result.n_particles * static_cast<std::size_t>(std::max(1, weakening->max_fractures())));
  for (double& u : quantiles) u = strength.uniform_open();
  if (parameters.breakage) system.enable_failure(*failure, *weakening, quantiles);

  LoadingSpec loading;
  loading.preload_N = units::kN_to_N(experiment.preload_kN);
  loading.pmax_N = units::kN_to_N(experiment.pmax_kN);
  loading.density_kg_m3 = spec.density_kg_m3;
  if (options.speed_mm_per_s) loading.fixed_speed_m_per_s = units::mm_to_m(*options.speed_mm_per_s);
  loading.target_inertial_number = options.target_inertial_number;
  loading.time_step_safety = options.time_step_safety;
  loading.record_every_m = units::mm_to_m(options.record_every_mm);

  const auto start = std::chrono::steady_clock::now();
  result.compression = run_compression(system, loading, hooks.snapshot, hooks.progress);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.particle_steps_per_s = double(result.n_particles) * double(result.compression.steps) / result.wall_s;
  // The plate is at z = 0, so the head at the preload is the specimen's height as a laboratory
  // measures it; the solid volume within 0.9 R is that of the packing (nothing has broken yet).
  const double region_radius = 0.9 * spec.mould_radius_m;
  result.porosity_at_preload =
      1.0 - solid_within_region_m3 / (M_PI * region_radius * region_radius * result.compression.preload_head_z_m);

  const double preload_z = result.compression.preload_head_z_m;
  for (const FractureEvent& f : system.fractures())
    result.fractures.push_back({f.particle, f.time_s, units::m_to_mm(preload_z - f.head_z_m), units::m_to_mm(f.x_m),
                                units::m_to_mm(f.y_m), units::m_to_mm(f.z_m), units::m_to_mm(f.diameter_m),
                                contact_kind_name(f.contact), f.normal_force_N, f.critical_force_N});

  std::vector<double> sieves_m;
  for (double s : experiment.sieves_mm) sieves_m.push_back(units::mm_to_m(s));
  const SieveSet sieves(sieves_m);
  std::vector<double> diameters;
  std::vector<int> fracture_counts;
  for (std::size_t i = 0; i < result.n_particles; ++i) {
    diameters.push_back(2.0 * system.particles().radius[i]);
    fracture_counts.push_back(system.particles().fracture_count[i]);
    result.n_fractured += system.particles().fractured[i] != 0;
  }
  result.sieves_mm = experiment.sieves_mm;
  result.retained_before_percent = sieve_spheres(sieves, diameters).retained_percent();
  result.retained_after_percent = sieve_after_fracture(sieves, diameters, fracture_counts, *fragments).retained_percent();
  result.bg_percent = breakage_index_percent(result.retained_before_percent, result.retained_after_percent);
  return result;
}

nlohmann::ordered_json RunResult::summary_json() const {
  nlohmann::ordered_json j;
  j["experiment"] = experiment_id;
  j["parameters"] = parameters_json(parameters);
  j["packing_seed"] = options.packing_seed;
  j["strength_seed"] = options.strength_seed;
  j["n_particles"] = n_particles;
  j["porosity"] = porosity;
  j["porosity_at_preload"] = porosity_at_preload;
  j["head_contacts_at_preload"] = compression.head_contacts_at_preload;
  j["deposition_friction"] = deposition_friction;
  j["packing_from_cache"] = packing_from_cache;
  j["bg_percent"] = bg_percent;
  j["n_fractured"] = n_fractured;
  j["peak_force_kN"] = compression.peak_force_N / 1e3;
  j["max_compression_mm"] = units::m_to_mm(compression.compression_at_peak_m);
  j["max_inertial_number"] = compression.max_inertial_number;
  j["steps"] = compression.steps;
  j["time_step_s"] = compression.time_step_s;
  j["time_step_safety_factor"] = compression.time_step_safety;
  j["critical_time_step_s"] = compression.critical_time_step_s;
  j["head_speed"] = options.speed_mm_per_s ? "fixed" : "controlled by inertial number";
  if (!options.speed_mm_per_s) j["target_inertial_number"] = options.target_inertial_number;
  j["wall_s"] = wall_s;
  j["packing_wall_s"] = packing_from_cache ? 0.0 : packing_wall_s;
  j["particle_steps_per_s"] = particle_steps_per_s;
  j["threads"] = threads;
  j["sieves_mm"] = sieves_mm;
  j["retained_before_percent"] = retained_before_percent;
  j["retained_after_percent"] = retained_after_percent;
  return j;
}

}  // namespace ugm
