#pragma once
// One simulated test as a value: RunSpec in, RunResult out (STYLE.md). Everything that simulates —
// `ugmcalib simulate`, the calibration, the scatter study, the synthetic laboratory — goes through
// `simulate`.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/loading_protocol.hpp"
#include "io/experiment.hpp"
#include "io/model_parameters_json.hpp"
#include "core/model_parameters.hpp"
#include "core/parameter_set.hpp"
#include "core/specimen.hpp"

namespace ugm {

struct RunOptions {
  std::uint64_t packing_seed = 1;
  std::uint64_t strength_seed = 1;
  std::optional<double> speed_mm_per_s;   // none: head speed controlled by the inertial number
  // The inertial number the controlled head speed aims at (core/loading_protocol.hpp). Below the
  // default, a design whose fracture cascades outrun the control (repeated fracture of a small
  // specimen) stays under the quasi-static limit at the cost of more steps. Part of a run's key only
  // where it differs from the default, so every run recorded before the option existed keeps its key.
  double target_inertial_number = default_target_inertial_number;
  bool default_speed_control() const { return target_inertial_number == default_target_inertial_number; }
  double time_step_safety = 0.35;
  double record_every_mm = 0.05;          // P_z(u_z) is recorded at least this often
  std::filesystem::path cache_dir = ".ugmcalib-cache";
  int threads = 0;                        // 0: OpenMP's default
  // How the specimen is built (core/specimen.hpp): the laboratory-like preparation since issue 14
  // (packing-v4: stiffened in sub-stages; packing-v3 in decades); a record without one was made
  // with PreparationSpec::legacy() (packing-v2).
  PreparationSpec preparation = PreparationSpec::laboratory();

  // Throws std::invalid_argument naming the option, its value and the range expected: a fixed
  // speed finite and in (0, max_head_speed_mm_per_s], time_step_safety in (0, 1], record_every_mm
  // in (0, 10], target_inertial_number in (0, 0.8 max_quasi_static_inertial_number], threads >= 0.
  // Called before anything is recorded.
  void validate() const;
};

// Above this the head outruns the specimen in any test here (MODEL.md's quasi-static check fails
// long before); a typing error, refused rather than simulated.
inline constexpr double max_head_speed_mm_per_s = 1000.0;
// A run whose largest inertial number after the preload exceeds this is not quasi-static (MODEL.md
// §8 aims at 5.5e-4; every shipped run stays below 7e-4): it is recorded as failed, never reused.
inline constexpr double max_quasi_static_inertial_number = 1e-3;
inline constexpr double max_target_inertial_number = 0.8 * max_quasi_static_inertial_number;

struct FractureRecord {
  std::uint32_t particle;
  double time_s;
  double compression_mm;      // head travel since the preload (negative: before it)
  double x_mm, y_mm, z_mm;
  double diameter_mm;
  std::string contact;        // particle, plate, cylinder, head
  double normal_force_N;
  double critical_force_N;
};

struct RunResult {
  std::string experiment_id;
  ModelParameters parameters;
  RunOptions options;
  std::size_t n_particles = 0;
  double porosity = 0.0;                  // of the packing, to its top surface (core/specimen.hpp)
  double porosity_at_preload = 0.0;       // within 0.9 R, to the head at the preload: the laboratory's measure
  double deposition_friction = 0.0;
  bool packing_from_cache = false;
  double packing_wall_s = 0.0;
  CompressionOutcome compression;
  std::vector<FractureRecord> fractures;
  std::size_t n_fractured = 0;
  double bg_percent = 0.0;
  std::vector<double> sieves_mm;
  std::vector<double> retained_before_percent, retained_after_percent;  // pan first
  double wall_s = 0.0;                    // loading only
  double particle_steps_per_s = 0.0;
  int threads = 1;

  nlohmann::ordered_json summary_json() const;
};

// The identity of a simulation: SHA-256 of everything its result depends on (the packing's key, the
// loading, the sieves, the parameters, the strength seed, the run options that change results, the
// physics version) and of nothing else (not the thread count, not the experiment's measurements).
// Equal keys give bit-identical results; the run database reuses runs by it.
std::string simulation_key(const Experiment& experiment, const ModelParameters& parameters, const RunOptions& options);

SpecimenSpec specimen_for(const Experiment& experiment, const ModelParameters& parameters, std::uint64_t packing_seed,
                          const PreparationSpec& preparation = PreparationSpec::laboratory());

// Hooks for the command line; both optional.
struct SimulationHooks {
  ProgressSink message;
  CompressionProgress progress;
  SnapshotSink snapshot;
};

RunResult simulate(const Experiment& experiment, const ModelParameters& parameters, const RunOptions& options,
                   const SimulationHooks& hooks = {});

}  // namespace ugm
