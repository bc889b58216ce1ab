#include "core/loading_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/time_step.hpp"

namespace ugm {

namespace {

constexpr int speed_update_interval = 200;
constexpr double max_speed_change = 0.1;
constexpr int stability_check_interval = 10;
constexpr double approach_end_fraction = 0.5;  // of the preload: where the approach speed ends
// Between half the preload and the preload the quasi-static limit does not apply yet (the curve
// starts at the preload), so the target inertial number starts at this multiple of I_target and
// falls linearly to I_target at the preload, where the speed is cut to the controlled one at once.
constexpr double seating_target_multiple = 4.0;

}  // namespace

std::optional<std::string> diagnose_instability(const DemSystem& system) {
  // Every tenth step of a run: the engine's order spares a copy, and of the particles in trouble
  // the one named is the first in the caller's order, as before the engine kept its own.
  const Particles& p = system.particles_in_engine_order();
  const Mould& mould = system.mould();
  std::optional<std::string> first;
  std::uint32_t first_index = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double speed = std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    const double rho = std::hypot(p.x[i], p.y[i]);
    std::string cause;
    if (!std::isfinite(p.x[i] + p.y[i] + p.z[i] + speed)) cause = "position or velocity is not finite";
    else if (rho > mould.inner_radius_m + p.radius[i] || p.z[i] < -p.radius[i] ||
             (mould.head_present && p.z[i] > mould.head_z_m + p.radius[i]))
      cause = "left the mould";
    else if (speed > runaway_speed_m_per_s) cause = "speed " + std::to_string(speed) + " m/s";
    if (cause.empty()) continue;
    const std::uint32_t index = system.caller_index(static_cast<std::uint32_t>(i));
    if (first && index > first_index) continue;
    std::ostringstream message;
    message << "unstable at step " << system.steps() << " (t = " << system.time_s() << " s): particle " << index
            << " (d = " << 2e3 * p.radius[i] << " mm at z = " << 1e3 * p.z[i] << " mm): " << cause
            << "; likely cause: time step too large for the contact stiffness (lower the time-step safety factor) "
               "or a head speed far from quasi-static";
    first = message.str();
    first_index = index;
  }
  return first;
}

namespace {
void check_stability(const DemSystem& system) {
  if (auto problem = diagnose_instability(system)) throw SimulationFailure(*problem);
}
}  // namespace

CompressionOutcome run_compression(DemSystem& system, const LoadingSpec& spec, const SnapshotSink& snapshot,
                                   const CompressionProgress& progress) {
  CompressionOutcome out;
  const Particles& p = system.particles();
  const TimeStepChoice dt_choice = stable_time_step(p, system.material(), spec.time_step_safety, 1.0);
  const double dt = dt_choice.time_step_s;
  out.time_step_s = dt;
  out.time_step_safety = dt_choice.safety_factor;
  out.critical_time_step_s = dt_choice.critical_time_step_s;
  double d_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) d_max = std::max(d_max, 2 * p.radius[i]);
  const double top = highest_top_m(p);

  Mould& mould = system.mould();
  constexpr double head_gap_m = 0.5e-3;  // "just above the packing"
  mould.head_present = true;
  mould.head_z_m = top + head_gap_m;
  double speed = spec.fixed_speed_m_per_s.value_or(spec.approach_speed_m_per_s);
  bool touched = false;       // P_z has reached half the preload: speed control is on
  double sigma_floor = 0.0;   // sigma_mean then: the control never asks for less
  auto target_inertial_number = [&](double force) {
    if (force >= spec.preload_N) return spec.target_inertial_number;
    const double to_preload = std::clamp((spec.preload_N - force) / ((1.0 - approach_end_fraction) * spec.preload_N), 0.0, 1.0);
    return spec.target_inertial_number * (1.0 + (seating_target_multiple - 1.0) * to_preload);
  };
  auto controlled_speed = [&](double sigma_mean, double height, double force) {
    // eq. 21 solved for the head speed at the target inertial number.
    return std::min(spec.max_speed_m_per_s,
                    target_inertial_number(force) * height * std::sqrt(sigma_mean / spec.density_kg_m3) / d_max);
  };
  mould.head_velocity_m_per_s = -speed;
  const double area = M_PI * mould.inner_radius_m * mould.inner_radius_m;

  bool preloaded = false, unloading = false;
  double next_record = 0.0;
  double next_snapshot_force = 0.25 * spec.pmax_N;
  const std::uint64_t first_step = system.steps();
  double inertial_number = 0.0;
  auto compression = [&] { return preloaded ? out.preload_head_z_m - mould.head_z_m : 0.0; };
  auto record = [&] {
    out.curve.push_back({compression(), system.wall_forces().head_N, system.time_s(), inertial_number, speed,
                         static_cast<int>(system.fractures().size()), unloading});
  };

  for (std::uint64_t k = 1;; ++k) {
    system.step(dt);
    const double force = system.wall_forces().head_N;
    if (k % stability_check_interval == 0) check_stability(system);

    const double height = mould.head_z_m;
    const double sigma_z = force / area;
    const double sigma_lateral = system.wall_forces().cylinder_radial_N / (2.0 * M_PI * mould.inner_radius_m * height);
    const double sigma_mean = (sigma_z + 2.0 * sigma_lateral) / 3.0;
    if (sigma_mean > 0.0) inertial_number = speed / height * d_max * std::sqrt(spec.density_kg_m3 / sigma_mean);  // eq. 21

    if (!preloaded && !touched && force >= approach_end_fraction * spec.preload_N) {
      // From here on the speed follows the stress; jump straight to it instead of easing down.
      touched = true;
      sigma_floor = sigma_mean;
      if (!spec.fixed_speed_m_per_s) {
        speed = controlled_speed(sigma_mean, height, force);
        mould.head_velocity_m_per_s = -speed;
      }
    }
    if (!preloaded && force >= spec.preload_N) {
      preloaded = true;
      out.preload_head_z_m = mould.head_z_m;
      out.head_contacts_at_preload = system.wall_forces().head_contacts;
      if (!spec.fixed_speed_m_per_s) {  // the seating boost ends here, at once
        speed = std::min(speed, controlled_speed(std::max(sigma_mean, sigma_floor), height, spec.preload_N));
        mould.head_velocity_m_per_s = -speed;
        if (sigma_mean > 0.0) inertial_number = speed / height * d_max * std::sqrt(spec.density_kg_m3 / sigma_mean);
      }
      record();
      next_record = spec.record_every_m;
      if (snapshot) snapshot("preload", system, 0.0);
    }
    if (touched && !unloading && !spec.fixed_speed_m_per_s && k % speed_update_interval == 0) {
      const double wanted = controlled_speed(std::max(sigma_mean, sigma_floor), height, preloaded ? spec.preload_N : force);
      speed = std::clamp(wanted, speed * (1 - max_speed_change), speed * (1 + max_speed_change));
      mould.head_velocity_m_per_s = unloading ? speed : -speed;
    }
    if (!preloaded) {
      if (progress && k % 2000 == 0) {
        char line[160];
        std::snprintf(line, sizeof line, "approach: head %.3f mm below the top, P %.3f kN", 1e3 * (top - mould.head_z_m),
                      force / 1e3);
        progress(0.0, line);
      }
      if ((top - mould.head_z_m) > spec.max_travel_m)
        throw SimulationFailure("the head travelled " + std::to_string(1e3 * (top - mould.head_z_m)) +
                                " mm without reaching the preload: the specimen does not carry load");
      continue;
    }
    if (!unloading) out.max_inertial_number = std::max(out.max_inertial_number, inertial_number);

    const double travel = compression();
    if (!unloading) {
      if (force > out.peak_force_N) out.peak_force_N = force, out.compression_at_peak_m = travel;
      if (travel >= next_record) {
        record();
        next_record = travel + spec.record_every_m;
      }
      if (snapshot && force >= next_snapshot_force && force < spec.pmax_N) {
        snapshot("load_" + std::to_string(static_cast<int>(std::round(100 * next_snapshot_force / spec.pmax_N))) + "pct",
                 system, travel);
        next_snapshot_force += 0.25 * spec.pmax_N;
      }
      if (force >= spec.pmax_N) {
        record();
        if (snapshot) snapshot("peak", system, travel);
        unloading = true;
        mould.head_velocity_m_per_s = speed;
        next_record = travel - spec.record_every_m;
      }
      if (travel > spec.max_travel_m)
        throw SimulationFailure("the head travelled " + std::to_string(1e3 * travel) + " mm after the preload without reaching Pmax " +
                                std::to_string(spec.pmax_N / 1e3) + " kN (peak " + std::to_string(out.peak_force_N / 1e3) + " kN)");
    } else {
      if (travel <= next_record) {
        record();
        next_record = travel - spec.record_every_m;
      }
      if (force < spec.unload_until_fraction * spec.pmax_N || travel < 0.0) {
        record();
        if (snapshot) snapshot("unloaded", system, travel);
        break;
      }
    }
    if (progress && k % 2000 == 0) {
      // The curve is roughly parabolic (MODEL.md §10), so travel, and time, go as sqrt(P / Pmax).
      const double fraction = unloading ? 0.9 + 0.1 * (1.0 - force / spec.pmax_N)
                                        : 0.9 * std::sqrt(std::max(0.0, force / spec.pmax_N));
      char line[160];
      std::snprintf(line, sizeof line, "u %.3f mm, P %.2f kN, I %.2e, %zu fractured", 1e3 * travel, force / 1e3,
                    inertial_number, system.fractures().size());
      progress(std::clamp(fraction, 0.0, 1.0), line);
    }
  }
  out.steps = system.steps() - first_step;
  return out;
}

}  // namespace ugm
