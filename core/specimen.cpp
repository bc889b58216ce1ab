#include "core/specimen.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "core/number_distribution.hpp"
#include "core/porosity.hpp"
#include "core/seeded_random.hpp"
#include "core/time_step.hpp"

namespace ugm {

namespace {

constexpr double deposition_softening = 1e-4;
constexpr double deposition_damping = 0.3;
constexpr double stiffening_damping = 0.7;
// How porosity within 0.9 R answered mu_dep on this project's specimens (packing seed 1, 2026-12):
// equal 13 mm spheres 0.4884 at mu_dep 0.265, slope 0.17 per unit mu_dep; the 2-16 mm Fuller
// specimen 0.4402 at 0.408, slope 0.27. The search starts from the line through that point (a
// first guess only: it still brackets and tunes until the target is met).
struct DepositionResponse {
  double friction, porosity, slope;
};
constexpr DepositionResponse equal_spheres_response{0.265, 0.4884, 0.17};
constexpr DepositionResponse graded_response{0.408, 0.4402, 0.27};
constexpr double settled_speed_m_per_s = 1e-3;   // RMS speed below this: at rest
constexpr double insertion_gap_m = 0.2e-3;       // clearance between spheres and to walls at insertion
constexpr double insertion_solid_fraction = 0.35;
constexpr double max_deposition_time_s = 3.0;
constexpr double deposition_friction_max = 0.7;
// Each stiffening stage only has to take up the overlaps of the softer one: a few thousand steps.
constexpr std::uint64_t stiffening_step_limit = 2500;

double sphere_volume(double d) { return M_PI / 6.0 * d * d * d; }

// Random sequential addition, largest first, uniformly in a column over the plate.
void insert_column(const std::vector<double>& diameters, double mould_radius, SeededRandom& random,
                   std::vector<double>& x, std::vector<double>& y, std::vector<double>& z) {
  const std::size_t n = diameters.size();
  const double solid = std::accumulate(diameters.begin(), diameters.end(), 0.0,
                                       [](double s, double d) { return s + sphere_volume(d); });
  const double height = solid / (insertion_solid_fraction * M_PI * mould_radius * mould_radius);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return diameters[a] > diameters[b]; });
  const double d_max = diameters[order.front()];
  const double cell = d_max + insertion_gap_m;
  auto key = [&](double px, double py, double pz) {
    const long ix = static_cast<long>(std::floor((px + mould_radius) / cell));
    const long iy = static_cast<long>(std::floor((py + mould_radius) / cell));
    const long iz = static_cast<long>(std::floor(pz / cell));
    return (iz * 4096 + iy) * 4096 + ix;
  };
  std::unordered_map<long, std::vector<std::size_t>> grid;
  x.assign(n, 0.0), y.assign(n, 0.0), z.assign(n, 0.0);
  double column = height;
  for (std::size_t i : order) {
    const double r = diameters[i] / 2.0;
    const double reach = mould_radius - r - insertion_gap_m;
    bool placed = false;
    for (int trial = 0; !placed; ++trial) {
      if (trial > 0 && trial % 20000 == 0) column *= 1.1;  // crowded: lengthen the column
      const double rr = reach * std::sqrt(random.uniform_open());
      const double theta = 2.0 * M_PI * random.uniform_open();
      const double px = rr * std::cos(theta), py = rr * std::sin(theta);
      const double pz = r + insertion_gap_m + (column - 2.0 * r - 2.0 * insertion_gap_m) * random.uniform_open();
      bool free = true;
      const long ix = static_cast<long>(std::floor((px + mould_radius) / cell));
      const long iy = static_cast<long>(std::floor((py + mould_radius) / cell));
      const long iz = static_cast<long>(std::floor(pz / cell));
      for (long dz = -1; dz <= 1 && free; ++dz)
        for (long dy = -1; dy <= 1 && free; ++dy)
          for (long dx = -1; dx <= 1 && free; ++dx) {
            const auto found = grid.find(((iz + dz) * 4096 + iy + dy) * 4096 + ix + dx);
            if (found == grid.end()) continue;
            for (std::size_t j : found->second) {
              const double limit = r + diameters[j] / 2.0 + insertion_gap_m;
              const double ex = px - x[j], ey = py - y[j], ez = pz - z[j];
              if (ex * ex + ey * ey + ez * ez < limit * limit) {
                free = false;
                break;
              }
            }
          }
      if (free) {
        x[i] = px, y[i] = py, z[i] = pz;
        grid[key(px, py, pz)].push_back(i);
        placed = true;
      }
    }
  }
}

// Root-mean-square speed: a few rattlers in the voids must not keep a whole packing "moving".
double rms_speed(const Particles& p) {
  double v2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) v2 += p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
  return std::sqrt(v2 / static_cast<double>(p.size()));
}

// Runs until every particle is at rest (after a minimum time), or the time limit.
std::uint64_t relax(DemSystem& system, const MaterialParameters& material, double minimum_time_s, double limit_s,
                    const ProgressSink& progress, std::uint64_t step_limit = 1000000) {
  const double dt = stable_time_step(system.particles(), material, 0.35, system.law_scale()).time_step_s;
  const double start = system.time_s();
  const auto wall_start = std::chrono::steady_clock::now();
  std::uint64_t steps = 0;
  double speed = INFINITY;
  while (system.time_s() - start < limit_s && steps < step_limit) {
    for (int k = 0; k < 100; ++k, ++steps) system.step(dt);
    speed = rms_speed(system.particles());
    if (progress && steps % 5000 == 0) {
      char line[160];
      std::snprintf(line, sizeof line, "    t %.3f s, rms speed %.3g m/s, %llu rebuilds", system.time_s() - start, speed,
                    static_cast<unsigned long long>(system.neighbour_rebuilds()));
      progress(line);
    }
    if (system.time_s() - start >= minimum_time_s && speed < settled_speed_m_per_s) break;
  }
  if (progress) {
    char line[200];
    std::snprintf(line, sizeof line, "  relax at scale %.0e: %llu steps of %.3g s, rms speed %.3g m/s, %.1f s", system.law_scale(),
                  static_cast<unsigned long long>(steps), dt, speed,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
    progress(line);
  }
  return steps;
}

Packing deposit(const SpecimenSpec& spec, const std::vector<double>& diameters, const std::vector<double>& x0,
                const std::vector<double>& y0, const std::vector<double>& z0, double deposition_friction,
                const ProgressSink& progress) {
  Particles particles;
  for (std::size_t i = 0; i < diameters.size(); ++i) {
    const double r = diameters[i] / 2.0;
    particles.add(x0[i], y0[i], z0[i], r, spec.density_kg_m3 * sphere_volume(diameters[i]), spec.reference_modulus_Pa);
  }
  MaterialParameters material;
  material.poisson_ratio = spec.poisson_ratio;
  material.friction = deposition_friction;
  material.wall_friction = deposition_friction;
  material.local_damping = deposition_damping;
  Mould mould{spec.mould_radius_m, 1e9, 0.0, false};
  const double d_min = *std::min_element(diameters.begin(), diameters.end());
  // A wide skin: falling particles would otherwise force a neighbour rebuild every few steps.
  DemSystem system(std::move(particles), material, mould, std::max(1.5e-3, 0.5 * d_min));
  system.set_law_scale(deposition_softening);

  const double column_top = *std::max_element(z0.begin(), z0.end());
  const double fall_time = std::sqrt(2.0 * column_top / material.gravity_m_per_s2);
  std::uint64_t steps = relax(system, material, fall_time, max_deposition_time_s, progress);
  // Stiffen in decades, relaxing after each, so the overlaps of the soft packing never meet the
  // full stiffness at once.
  // Each stage releases the energy of the softer stage's overlaps: settle it with the static
  // damping PFC uses (0.7).
  system.set_local_damping(stiffening_damping);
  for (double scale : {1e-3, 1e-2, 1e-1, 1.0}) {
    system.set_law_scale(scale);
    steps += relax(system, material, 0.0, 0.5, progress, stiffening_step_limit);
  }
  material.friction = spec.friction;
  material.wall_friction = spec.wall_friction;
  system.set_friction(spec.friction, spec.wall_friction);
  steps += relax(system, material, 0.0, 0.5, progress, stiffening_step_limit);
  // The loading starts from positions alone (as read back from the packing file), so the state
  // handed over must carry no history: forget it and let the contacts find their loading-curve
  // overlaps, twice, until what is left is below the reversible limit.
  for (int pass = 0; pass < 2; ++pass) {
    system.forget_contact_histories();
    steps += relax(system, material, 0.0, 0.5, progress, stiffening_step_limit);
  }

  const Particles& p = system.particles();
  Packing packing;
  packing.x_m = p.x, packing.y_m = p.y, packing.z_m = p.z, packing.radius_m = p.radius;
  const PorosityMeasurement porosity = measure_porosity(p, spec.mould_radius_m);
  packing.porosity = porosity.porosity;
  packing.top_m = porosity.top_m;
  packing.deposition_friction = deposition_friction;
  packing.steps = steps;
  return packing;
}

}  // namespace

std::vector<double> specimen_diameters(const SpecimenSpec& spec) {
  if (!(spec.solid_mass_kg > 0.0)) throw std::invalid_argument("specimen: mass must be positive");
  const double solid_volume = spec.solid_mass_kg / spec.density_kg_m3;
  SeededRandom random(spec.packing_seed);
  if (const auto* equal = std::get_if<EqualSpheres>(&spec.sizes)) {
    const double count = std::max(1.0, std::round(solid_volume / sphere_volume(equal->diameter_m)));
    if (!(count <= static_cast<double>(max_dem_particles)))
      throw std::invalid_argument("specimen: " + std::to_string(count) + " equal spheres; at most " + std::to_string(max_dem_particles));
    return std::vector<double>(static_cast<std::size_t>(count), equal->diameter_m);
  }
  const NumberDistribution distribution(std::get<VolumeGradation>(spec.sizes));
  return sample_diameters(distribution, particle_count_for_solid_volume(distribution, solid_volume), random);
}

Packing prepare_packing(const SpecimenSpec& spec, const ProgressSink& progress) {
  if (!(spec.target_porosity > 0.2 && spec.target_porosity < 0.8))
    throw std::invalid_argument("specimen: target porosity must lie in (0.2, 0.8), got " + std::to_string(spec.target_porosity));
  const auto start = std::chrono::steady_clock::now();
  const std::vector<double> diameters = specimen_diameters(spec);
  // The column is drawn from its own stream so the sizes do not depend on how insertion goes.
  SeededRandom placement(spec.packing_seed ^ 0x9E3779B97F4A7C15ULL);
  std::vector<double> x0, y0, z0;
  insert_column(diameters, spec.mould_radius_m, placement, x0, y0, z0);

  auto say = [&](const Packing& p) {
    if (!progress) return;
    char line[200];
    std::snprintf(line, sizeof line, "deposition %d: mu_dep %.4f -> porosity %.4f (target %.4f), %llu steps", p.attempts,
                  p.deposition_friction, p.porosity, spec.target_porosity, static_cast<unsigned long long>(p.steps));
    progress(line);
  };

  // Porosity rises with mu_dep. Bracket the target, then interpolate (regula falsi, Illinois).
  std::uint64_t total_steps = 0;
  int attempts = 0;
  auto attempt = [&](double mu) {
    Packing p = deposit(spec, diameters, x0, y0, z0, mu, progress);
    total_steps += p.steps;
    p.attempts = ++attempts;
    say(p);
    return p;
  };
  const double tolerance = spec.porosity_tolerance;
  Packing best;
  double best_error = INFINITY;
  auto consider = [&](const Packing& p) {
    const double error = std::abs(p.porosity - spec.target_porosity);
    if (error < best_error) best_error = error, best = p;
    return error <= tolerance;
  };

  double lo_mu = 0.0, hi_mu = deposition_friction_max;
  double lo_phi = NAN, hi_phi = NAN;
  const DepositionResponse response =
      std::holds_alternative<EqualSpheres>(spec.sizes) ? equal_spheres_response : graded_response;
  const double porosity_per_friction = response.slope;
  // A function of the spec alone, so the packing is too (never a hint from another seed).
  const double first = std::clamp(response.friction + (spec.target_porosity - response.porosity) / response.slope, 0.0,
                                  deposition_friction_max);
  Packing p = attempt(first);
  bool done = consider(p);
  if (!done) {
    if (p.porosity < spec.target_porosity) lo_mu = first, lo_phi = p.porosity;
    else hi_mu = first, hi_phi = p.porosity;
    // Step towards the target with the typical slope, overshooting a little so that the two
    // depositions bracket it; widen to the end of the range if they still do not.
    for (double overshoot : {1.3, 100.0}) {
      if (done || (!std::isnan(lo_phi) && !std::isnan(hi_phi))) break;
      const double step = overshoot * (spec.target_porosity - p.porosity) / porosity_per_friction;
      const double mu = std::clamp(first + step, 0.0, deposition_friction_max);
      Packing q = attempt(mu);
      done = consider(q);
      if (q.porosity < spec.target_porosity) lo_mu = mu, lo_phi = q.porosity;
      else hi_mu = mu, hi_phi = q.porosity;
      if (mu == 0.0 || mu == deposition_friction_max) break;
    }
  }
  const bool bracketed = !done && lo_phi <= spec.target_porosity && hi_phi >= spec.target_porosity;
  int side = 0;
  for (int iteration = 0; bracketed && !done && iteration < 8; ++iteration) {
    const double mu = lo_mu + (spec.target_porosity - lo_phi) * (hi_mu - lo_mu) / (hi_phi - lo_phi);
    Packing q = attempt(std::clamp(mu, lo_mu + 0.02 * (hi_mu - lo_mu), hi_mu - 0.02 * (hi_mu - lo_mu)));
    done = consider(q);
    if (q.porosity < spec.target_porosity) {
      lo_mu = q.deposition_friction, lo_phi = q.porosity;
      if (side == -1) hi_phi = spec.target_porosity + 0.5 * (hi_phi - spec.target_porosity);
      side = -1;
    } else {
      hi_mu = q.deposition_friction, hi_phi = q.porosity;
      if (side == 1) lo_phi = spec.target_porosity - 0.5 * (spec.target_porosity - lo_phi);
      side = 1;
    }
  }
  if (!done && progress) {
    char line[200];
    std::snprintf(line, sizeof line, "warning: target porosity %.4f not reached within %.4f; best %.4f at mu_dep %.4f",
                  spec.target_porosity, tolerance, best.porosity, best.deposition_friction);
    progress(line);
  }
  best.attempts = attempts;
  best.steps = total_steps;
  best.generator_version = packing_generator_version;
  best.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return best;
}

}  // namespace ugm
