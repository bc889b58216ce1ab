#pragma once
// The laterally confined uniaxial compression test (MODEL.md §1, §8): the head approaches the
// packing, the displacement origin is set where P_z first reaches the preload, the head moves down
// until P_z >= Pmax, then back up until the specimen lets go of it.
//
// Head speed (decision, issue 3): after the preload it is controlled by the inertial number,
// v = I_target H sqrt(sigma_mean / rho) / d_max (eq. 21 solved for the strain rate), with
// I_target = 5.5e-4, 0.55 of the quasi-static limit 1e-3 (the control lags the stress, and the stress of one step fluctuates, by up to ~1.5x,
// so the largest I stays below the limit); the speed is updated every 200 steps
// and changes by at most 10 % per update. The approach runs at 100 mm/s (a rigid head meeting a
// resting particle at that speed exerts a few N) until P_z reaches half the preload; there the
// controlled speed takes over at once, with sigma_mean of that moment as its floor. Unloading runs
// at the speed of the peak (it would only slow down as the stress falls). A fixed speed
// may be given instead (--speed-mm-per-s).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/dem_system.hpp"

namespace ugm {

inline constexpr double default_target_inertial_number = 5.5e-4;

struct LoadingSpec {
  double preload_N = 1e3;
  double pmax_N = 35e3;
  double density_kg_m3 = 2650.0;
  std::optional<double> fixed_speed_m_per_s;   // none: controlled by the inertial number
  double target_inertial_number = default_target_inertial_number;
  double approach_speed_m_per_s = 0.1;         // until P_z reaches half the preload
  double max_speed_m_per_s = 0.2;
  double record_every_m = 0.05e-3;             // P_z(u_z) at least every 0.05 mm of head travel
  double time_step_safety = 0.35;
  double unload_until_fraction = 0.01;         // stop unloading when P_z < this * Pmax
  double max_travel_m = 0.06;                  // give up (as failed) beyond this head travel
};

struct CurvePoint {
  double compression_m;      // head travel since P_z first reached the preload
  double force_N;            // P_z
  double time_s;
  double inertial_number;
  double head_speed_m_per_s;
  int fractured;             // particles fractured so far
  bool unloading;
};

struct CompressionOutcome {
  std::vector<CurvePoint> curve;
  double peak_force_N = 0.0;
  double compression_at_peak_m = 0.0;
  double max_inertial_number = 0.0;            // after the preload, while loading
  double time_step_s = 0.0;
  double time_step_safety = 0.0;
  double critical_time_step_s = 0.0;
  std::uint64_t steps = 0;
  double preload_head_z_m = 0.0;  // = specimen height at the preload: the plate is at z = 0
  int head_contacts_at_preload = 0;  // spheres touching the head then: how flat the top met it
};

// Thrown when a run goes unstable: the message names the step, the particle and the likely cause.
struct SimulationFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Fracture releases stored energy and can kick a particle to a few m/s for a moment; a run with a
// particle at this speed has gone unstable.
inline constexpr double runaway_speed_m_per_s = 50.0;

// The first particle (by index) that is not finite, outside the mould or running away, as a
// message naming the step, the particle and the likely cause; nothing when all is well.
std::optional<std::string> diagnose_instability(const DemSystem& system);

// Snapshot hook: called at the preload, every quarter of Pmax, at the peak and at the end.
using SnapshotSink = std::function<void(const std::string& stage, const DemSystem& system, double compression_m)>;
// Progress hook: fraction done (by force, then unloading), and a line of state.
using CompressionProgress = std::function<void(double fraction, const std::string& state)>;

CompressionOutcome run_compression(DemSystem& system, const LoadingSpec& spec,
                                   const SnapshotSink& snapshot = {}, const CompressionProgress& progress = {});

}  // namespace ugm
