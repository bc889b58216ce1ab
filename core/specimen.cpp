#include "core/specimen.hpp"

#include "core/strike_off.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "core/number_distribution.hpp"
#include "core/number_text.hpp"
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
// packing-v3 (4 layers, 20 N plate, porosity to the plate): equal spheres 0.490 at 0.505 (mean of
// 16 seeds), slope 0.21; graded: the v2 slope, shifted as the equal spheres were (a first guess).
constexpr DepositionResponse layered_equal_spheres_response{0.505, 0.490, 0.21};
constexpr DepositionResponse layered_graded_response{0.55, 0.4402, 0.27};
// packing-v4 (the stiffening in sub-stages keeps the porosity the deposition left, which the
// decades raised): equal spheres 0.490 at 0.550 (mean of the 8 tuned seeds), the v3 slope; the
// dense_50kN specimen of seed 1: 0.4238, 0.4366, 0.4437 and 0.4405 at 0.549, 0.627, 0.700 and
// 0.662, slope 0.13.
constexpr DepositionResponse substaged_equal_spheres_response{0.550, 0.490, 0.21};
constexpr DepositionResponse substaged_graded_response{0.662, 0.4405, 0.13};
constexpr double settled_speed_m_per_s = 1e-3;   // RMS speed below this: at rest
constexpr double insertion_gap_m = 0.2e-3;       // clearance between spheres and to walls at insertion
constexpr double insertion_solid_fraction = 0.35;
constexpr double max_deposition_time_s = 3.0;
constexpr int strike_off_passes = 3;
constexpr double porosity_noise_per_sqrt_particle = 0.04;  // strike off, settle, look again
constexpr double deposition_friction_max = 0.7;
// The hand-over settle: a limit that a packing meeting no criterion still ends in (about 0.9 s
// of the real law for 13 mm spheres).
constexpr double handover_time_limit_s = 1.0;
constexpr std::uint64_t plateau_window_steps = 5000;
constexpr int bedding_ramp_steps = 2000;
constexpr std::uint64_t bedding_hold_step_limit = 20000;
constexpr std::uint64_t handover_step_limit = 200000;

double sphere_volume(double d) { return M_PI / 6.0 * d * d * d; }

// Random sequential addition, largest first, uniformly in a column over z = 0.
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

using StepHook = std::function<void(DemSystem&, double dt)>;

// Runs until every particle is at rest (after a minimum time), or the time limit.
// With `until_plateau`, it also stops once the RMS speed falls by less than 5 % over 5000 steps: a
// packing can keep a few rattlers moving (dense specimens: about 3 cm/s RMS, set by a few of the
// 15 000 spheres), and waiting for them would cost minutes and change nothing the head meets.
std::uint64_t relax(DemSystem& system, const MaterialParameters& material, double minimum_time_s, double limit_s,
                    const ProgressSink& progress, std::uint64_t step_limit = 1000000,
                    double settled_speed = settled_speed_m_per_s, const StepHook& after_step = {}, bool until_plateau = false) {
  const double dt = stable_time_step(system.particles(), material, 0.35, system.law_scale()).time_step_s;
  const double start = system.time_s();
  const auto wall_start = std::chrono::steady_clock::now();
  std::uint64_t steps = 0;
  double speed = INFINITY, speed_a_window_ago = INFINITY;
  while (system.time_s() - start < limit_s && steps < step_limit) {
    for (int k = 0; k < 100; ++k, ++steps) {
      system.step(dt);
      if (after_step) after_step(system, dt);
    }
    speed = rms_speed(system.particles());
    if (progress && steps % 5000 == 0) {
      char line[200];
      std::snprintf(line, sizeof line, "    t %.4f s, rms speed %.3g m/s, %zu contacts, %llu rebuilds", system.time_s() - start, speed,
                    system.contact_count(), static_cast<unsigned long long>(system.neighbour_rebuilds()));
      std::string text = line;
      if (system.mould().head_present) {
        std::snprintf(line, sizeof line, ", plate at %.3f mm", 1e3 * system.mould().head_z_m);
        text += line;
      }
      progress(text);
    }
    if (system.time_s() - start >= minimum_time_s && speed < settled_speed) break;
    if (until_plateau && steps % plateau_window_steps == 0) {
      if (speed > 0.95 * speed_a_window_ago) break;
      speed_a_window_ago = speed;
    }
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

// A plate resting on the top under its own weight: a rigid body moving in z, integrated by the same
// leapfrog with the same local damping as a particle (so it is as stable as they are at any
// stiffness), its mass that of its weight. Decision (issue 14): this is how the top is levelled, as
// a laboratory levels a loose fill under a light cover plate; the plate's underside at rest is the
// surface the porosity is measured to, which is where the head meets the specimen at the preload.
// While the specimen is bedded in, the same plate is pressed down by a larger load.
struct RestingPlate {
  double weight_N;
  double load_N = weight_N;      // its weight, or the bedding load
  double velocity_m_per_s = 0.0;
  void after_step(DemSystem& system, double dt, double gravity, double damping) {
    const double force = system.wall_forces().head_N - load_N;  // upwards
    const double sign = velocity_m_per_s > 0.0 ? 1.0 : velocity_m_per_s < 0.0 ? -1.0 : 0.0;
    velocity_m_per_s += dt * (force - damping * std::abs(force) * sign) * gravity / weight_N;
    system.mould().head_velocity_m_per_s = velocity_m_per_s;
  }
};

// The law scales of the stiffening, from the deposition softening to the real law: `per_decade`
// geometric steps in each decade, the last exactly 1. One per decade is spelled out, so the
// decades of packing-v2 and v3 stay the same doubles whatever std::pow rounds to.
std::vector<double> stiffening_scales(int per_decade) {
  if (per_decade == 1) return {1e-3, 1e-2, 1e-1, 1.0};
  const int count = static_cast<int>(std::lround(-std::log10(deposition_softening))) * per_decade;
  std::vector<double> scales;
  for (int k = 1; k < count; ++k) scales.push_back(deposition_softening * std::pow(10.0, double(k) / per_decade));
  scales.push_back(1.0);
  return scales;
}

// Insertion positions of each layer, relative to the layer's base (z = 0 at the top of the layer
// below): a function of the spec and packing seed alone, drawn once for every deposition tried.
struct LayerColumns {
  std::vector<int> layer_of;           // per particle
  std::vector<double> x, y, z;         // per particle, relative to its layer's base
};

LayerColumns layer_columns(const std::vector<double>& diameters, int layers, double mould_radius, SeededRandom& placement) {
  LayerColumns c;
  const std::size_t n = diameters.size();
  c.layer_of.assign(n, 0);
  c.x.assign(n, 0.0), c.y.assign(n, 0.0), c.z.assign(n, 0.0);
  if (layers == 1) {
    insert_column(diameters, mould_radius, placement, c.x, c.y, c.z);
    return c;
  }
  // Equal mass and gradation per layer: the sizes, largest first, dealt out to the layers in turn.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return diameters[a] > diameters[b]; });
  for (std::size_t k = 0; k < n; ++k) c.layer_of[order[k]] = static_cast<int>(k % static_cast<std::size_t>(layers));
  for (int layer = 0; layer < layers; ++layer) {
    std::vector<std::size_t> members;
    std::vector<double> d;
    for (std::size_t i = 0; i < n; ++i)
      if (c.layer_of[i] == layer) members.push_back(i), d.push_back(diameters[i]);
    if (members.empty()) continue;
    std::vector<double> lx, ly, lz;
    insert_column(d, mould_radius, placement, lx, ly, lz);
    for (std::size_t k = 0; k < members.size(); ++k) c.x[members[k]] = lx[k], c.y[members[k]] = ly[k], c.z[members[k]] = lz[k];
  }
  return c;
}

// A deposition tried, with the state it ended in, so that the one chosen can be settled further
// without depositing it again.
struct Deposition {
  std::unique_ptr<DemSystem> system;
  std::unique_ptr<RestingPlate> plate;  // none without a levelling plate
  std::optional<double> bedded_surface_m;  // the plate's underside under the bedding load
  MaterialParameters material;
  Packing packing;                      // as measured at the end of deposit()
};

StepHook plate_hook_of(const Deposition& d) {
  if (!d.plate) return {};
  RestingPlate* plate = d.plate.get();
  const double gravity = d.material.gravity_m_per_s2;
  return [plate, gravity](DemSystem& s, double dt) { plate->after_step(s, dt, gravity, s.material().local_damping); };
}

// Positions, porosity to the top surface and hand-over speed of the state a deposition is in.
void measure_into(const Deposition& d, const SpecimenSpec& spec, Packing& packing) {
  const Particles& p = d.system->particles();
  packing.x_m = p.x, packing.y_m = p.y, packing.z_m = p.z, packing.radius_m = p.radius;
  const std::optional<double> surface =
      d.bedded_surface_m ? d.bedded_surface_m : d.plate ? std::optional<double>(d.system->mould().head_z_m) : std::nullopt;
  const PorosityMeasurement porosity = measure_porosity(p, spec.mould_radius_m, 0.9, surface);
  packing.porosity = porosity.porosity;
  packing.top_m = porosity.top_m;
  packing.handover_rms_speed_m_per_s = rms_speed(p);
}

Deposition deposit(const SpecimenSpec& spec, const std::vector<double>& diameters, const LayerColumns& columns, double deposition_friction,
                   const ProgressSink& progress) {
  const PreparationSpec& prep = spec.preparation;
  MaterialParameters material;
  material.poisson_ratio = spec.poisson_ratio;
  material.friction = deposition_friction;
  material.wall_friction = deposition_friction;
  material.local_damping = deposition_damping;
  Mould mould{spec.mould_radius_m, 1e9, 0.0, false};
  const double d_min = *std::min_element(diameters.begin(), diameters.end());
  // A wide skin: falling particles would otherwise force a neighbour rebuild every few steps.
  const double skin = std::max(1.5e-3, 0.5 * d_min);
  const std::size_t n = diameters.size();

  // Layer by layer: a new system of the particles placed so far (in particle order, so the last one
  // holds them all in order), the new layer inserted over the settled ones. The contact histories of
  // the settled layers are forgotten at each insertion; they are softened deposition contacts.
  std::vector<double> x(n, 0.0), y(n, 0.0), z(n, 0.0);
  std::unique_ptr<DemSystem> system;
  std::uint64_t steps = 0;
  for (int layer = 0; layer < prep.layers; ++layer) {
    double base = 0.0, column_top = 0.0;
    if (system) base = highest_top_m(system->particles()) + insertion_gap_m;
    Particles particles;
    for (std::size_t i = 0; i < n; ++i) {
      if (columns.layer_of[i] > layer) continue;
      if (columns.layer_of[i] == layer) {
        x[i] = columns.x[i], y[i] = columns.y[i], z[i] = base + columns.z[i];
        column_top = std::max(column_top, columns.z[i]);
      }
      particles.add(x[i], y[i], z[i], diameters[i] / 2.0, spec.density_kg_m3 * sphere_volume(diameters[i]), spec.reference_modulus_Pa);
    }
    system = std::make_unique<DemSystem>(std::move(particles), material, mould, skin);
    system->set_law_scale(deposition_softening);
    const double fall_time = std::sqrt(2.0 * column_top / material.gravity_m_per_s2);
    if (progress && prep.layers > 1) progress("  layer " + std::to_string(layer + 1) + " of " + std::to_string(prep.layers));
    steps += relax(*system, material, fall_time, max_deposition_time_s, progress);
    const Particles& p = system->particles();
    for (std::size_t k = 0, i = 0; i < n; ++i)
      if (columns.layer_of[i] <= layer) x[i] = p.x[k], y[i] = p.y[k], z[i] = p.z[k], ++k;
  }
  const double d_max = *std::max_element(diameters.begin(), diameters.end());
  for (int pass = 0; prep.strike_off_fraction_of_largest_diameter > 0.0 && pass < strike_off_passes; ++pass) {
    const int moved = strike_off(x, y, z, diameters, spec.mould_radius_m, prep.strike_off_fraction_of_largest_diameter * d_max,
                                  insertion_gap_m);
    if (progress) progress("  strike-off: " + std::to_string(moved) + " proud spheres moved into the hollows");
    if (moved == 0) break;
    Particles particles;
    for (std::size_t i = 0; i < n; ++i)
      particles.add(x[i], y[i], z[i], diameters[i] / 2.0, spec.density_kg_m3 * sphere_volume(diameters[i]), spec.reference_modulus_Pa);
    system = std::make_unique<DemSystem>(std::move(particles), material, mould, skin);
    system->set_law_scale(deposition_softening);
    steps += relax(*system, material, 0.05, max_deposition_time_s, progress);
    const Particles& p = system->particles();
    for (std::size_t i = 0; i < n; ++i) x[i] = p.x[i], y[i] = p.y[i], z[i] = p.z[i];
  }

  Deposition d;
  d.material = material;
  const double plate_weight = prep.plate_weight_N(spec.mould_radius_m);
  if (plate_weight > 0.0) {
    d.plate = std::make_unique<RestingPlate>(RestingPlate{plate_weight});
    system->mould().head_present = true;
    system->mould().head_z_m = highest_top_m(system->particles()) + insertion_gap_m;
  }
  const StepHook plate_hook = plate_hook_of(d);
  // Until at rest, or the RMS speed stops falling (a window of 5000 steps: never within packing-v2's
  // and v3's 2500), or the preparation's limit.
  const std::uint64_t stiffening_steps = static_cast<std::uint64_t>(prep.stiffening_steps);
  if (d.plate) steps += relax(*system, material, 0.05, max_deposition_time_s, progress, 1000000, settled_speed_m_per_s, plate_hook);
  // The spheres only creep from here on: a narrow skin makes each step several times cheaper for a
  // graded specimen (its 2 mm spheres had about four times the candidates they touch) and changes
  // no result (DemSystem::set_skin).
  system->set_skin(creeping_skin_m(d_min));
  system->set_settling_drag(prep.settling_drag_per_s);
  // Stiffen in decades, or in stiffening_substages geometric steps per decade, relaxing after each,
  // so the overlaps of the soft packing never meet the full stiffness at once.
  // Each stage releases the energy of the softer stage's overlaps: settle it with the static
  // damping PFC uses (0.7).
  system->set_local_damping(stiffening_damping);
  for (double scale : stiffening_scales(prep.stiffening_substages)) {
    system->set_law_scale(scale);
    steps += relax(*system, material, 0.0, 0.5, progress, stiffening_steps, settled_speed_m_per_s, plate_hook, true);
  }
  if (d.plate && prep.bedding_load_N > 0.0) {
    // Bedding in: the load rises to the bedding load over a few thousand steps, is held until the
    // packing is at rest, and falls back to the plate's weight. The surface under it is where the
    // head of the test will find the specimen at that load.
    const double dt = stable_time_step(system->particles(), material, 0.35, 1.0).time_step_s;
    for (int k = 1; k <= bedding_ramp_steps; ++k) {
      d.plate->load_N = plate_weight + (prep.bedding_load_N - plate_weight) * k / bedding_ramp_steps;
      system->step(dt);
      plate_hook(*system, dt);
    }
    steps += bedding_ramp_steps;
    steps += relax(*system, material, 0.0, 0.5, progress, bedding_hold_step_limit, settled_speed_m_per_s, plate_hook);
    d.bedded_surface_m = system->mould().head_z_m;
    d.plate->load_N = plate_weight;
    steps += relax(*system, material, 0.0, 0.5, progress, stiffening_steps, settled_speed_m_per_s, plate_hook, true);
  }
  material.friction = spec.friction;
  material.wall_friction = spec.wall_friction;
  system->set_friction(spec.friction, spec.wall_friction);
  steps += relax(*system, material, 0.0, 0.5, progress, stiffening_steps, settled_speed_m_per_s, plate_hook, true);
  // The loading starts from positions alone (as read back from the packing file), so the state
  // handed over must carry no history: forget it and let the contacts find their loading-curve
  // overlaps, twice, until what is left is below the reversible limit.
  for (int pass = 0; pass < 2; ++pass) {
    system->forget_contact_histories();
    steps += relax(*system, material, 0.0, 0.5, progress, stiffening_steps, settled_speed_m_per_s, plate_hook, true);
  }
  d.material = material;
  d.system = std::move(system);
  measure_into(d, spec, d.packing);
  d.packing.deposition_friction = deposition_friction;
  d.packing.steps = steps;
  return d;
}

// Settles the chosen deposition at the real law until its RMS speed is below the hand-over
// criterion (only the one chosen: this is the slow part, at the real law's small time step), and
// measures it again.
void settle_for_handover(Deposition& d, const SpecimenSpec& spec, const ProgressSink& progress, Packing& packing) {
  const double criterion = spec.preparation.handover_rms_speed_m_per_s;
  if (!(criterion > 0.0)) return;
  packing.steps +=
      relax(*d.system, d.material, 0.0, handover_time_limit_s, progress, handover_step_limit, criterion, plate_hook_of(d), true);
  measure_into(d, spec, packing);
}

}  // namespace

const char* generator_version_of(const PreparationSpec& preparation) {
  if (preparation.is_legacy()) return packing_generator_version;
  return preparation.stiffening_substages == 1 ? layered_packing_generator_version : substaged_packing_generator_version;
}

double PreparationSpec::plate_weight_N(double mould_radius_m) const {
  return levelling_plate_N > 0.0 ? levelling_plate_N : 1e3 * levelling_plate_kPa * M_PI * mould_radius_m * mould_radius_m;
}

void PreparationSpec::validate() const {
  auto refuse = [](const std::string& field, double value, const std::string& expected) {
    throw std::invalid_argument("specimen preparation: " + field + " " + number_text(value) + ": expected " + expected);
  };
  if (!(layers >= 1 && layers <= 50)) refuse("layers", layers, "1 to 50 layers");
  if (!(levelling_plate_kPa >= 0.0 && levelling_plate_kPa <= 100.0))
    refuse("levelling_plate_kPa", levelling_plate_kPa, "a plate pressure in [0, 100] kPa");
  if (!(levelling_plate_N >= 0.0 && levelling_plate_N <= 1e4)) refuse("levelling_plate_N", levelling_plate_N, "a plate weight in [0, 1e4] N");
  if (levelling_plate_kPa > 0.0 && levelling_plate_N > 0.0)
    refuse("levelling_plate_N", levelling_plate_N, "0 when the plate is given by its pressure (levelling_plate_kPa " + number_text(levelling_plate_kPa) + ")");
  if (bedding_load_N > 0.0 && !(levelling_plate_kPa > 0.0 || levelling_plate_N > 0.0))
    refuse("bedding_load_N", bedding_load_N, "0 without a levelling plate (it is the plate that is pressed down)");
  if (!(fixed_deposition_friction >= 0.0 && fixed_deposition_friction <= deposition_friction_max))
    refuse("fixed_deposition_friction", fixed_deposition_friction, "0 (tuned) or a friction in (0, " + number_text(deposition_friction_max) + "]");
  if (!(handover_rms_speed_m_per_s >= 0.0 && handover_rms_speed_m_per_s <= 0.1))
    refuse("handover_rms_speed_m_per_s", handover_rms_speed_m_per_s, "an RMS speed in [0, 0.1] m/s");
  if (!(porosity_tolerance >= 5e-4 && porosity_tolerance <= 0.05))
    refuse("porosity_tolerance", porosity_tolerance, "a porosity tolerance in [0.0005, 0.05]");
  if (!(strike_off_fraction_of_largest_diameter >= 0.0 && strike_off_fraction_of_largest_diameter <= 1.0))
    refuse("strike_off_fraction_of_largest_diameter", strike_off_fraction_of_largest_diameter, "0 (none) or a fraction of the largest diameter in (0, 1]");
  if (!(stiffening_steps >= 100 && stiffening_steps <= 1000000))
    refuse("stiffening_steps", stiffening_steps, "a step limit in [100, 1000000]");
  if (!(stiffening_substages >= 1 && stiffening_substages <= 100))
    refuse("stiffening_substages", stiffening_substages, "1 to 100 steps per decade");
  if (!(settling_drag_per_s >= 0.0 && settling_drag_per_s <= 1e5))
    refuse("settling_drag_per_s", settling_drag_per_s, "0 (none) or a drag rate in (0, 1e5] per s");
}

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
  spec.preparation.validate();
  if (!(spec.target_porosity > 0.2 && spec.target_porosity < 0.8))
    throw std::invalid_argument("specimen: target porosity must lie in (0.2, 0.8), got " + std::to_string(spec.target_porosity));
  const auto start = std::chrono::steady_clock::now();
  const std::vector<double> diameters = specimen_diameters(spec);
  // The column is drawn from its own stream so the sizes do not depend on how insertion goes.
  SeededRandom placement(spec.packing_seed ^ 0x9E3779B97F4A7C15ULL);
  const LayerColumns columns = layer_columns(diameters, spec.preparation.layers, spec.mould_radius_m, placement);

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
  Deposition latest, chosen;
  auto attempt = [&](double mu) {
    latest = deposit(spec, diameters, columns, mu, progress);
    Packing& p = latest.packing;
    total_steps += p.steps;
    p.attempts = ++attempts;
    say(p);
    return p;
  };
  // Never tighter than the packing's own noise: porosity(mu_dep) jumps by about 0.04 / sqrt(N)
  // between neighbouring mu_dep (measured: +-0.02 for the 100 spheres of the test moulds, +-0.002
  // for the 492 of single_35kN), and asking for less only re-rolls the deposition.
  const double tolerance = std::max(spec.preparation.porosity_tolerance, porosity_noise_per_sqrt_particle / std::sqrt(double(diameters.size())));
  Packing best;
  double best_error = INFINITY;
  auto consider = [&](const Packing& p) {
    const double error = std::abs(p.porosity - spec.target_porosity);
    if (error < best_error) best_error = error, best = p, chosen = std::move(latest);
    return error <= tolerance;
  };

  double lo_mu = 0.0, hi_mu = deposition_friction_max;
  double lo_phi = NAN, hi_phi = NAN;
  const bool equal = std::holds_alternative<EqualSpheres>(spec.sizes);
  const DepositionResponse response = spec.preparation.is_legacy()                ? (equal ? equal_spheres_response : graded_response)
                                      : spec.preparation.stiffening_substages == 1 ? (equal ? layered_equal_spheres_response : layered_graded_response)
                                                                                   : (equal ? substaged_equal_spheres_response : substaged_graded_response);
  const double porosity_per_friction = response.slope;
  // A function of the spec alone, so the packing is too (never a hint from another seed).
  const double fixed = spec.preparation.fixed_deposition_friction;
  const double first = fixed > 0.0 ? fixed
                                   : std::clamp(response.friction + (spec.target_porosity - response.porosity) / response.slope, 0.0,
                                                deposition_friction_max);
  Packing p = attempt(first);
  bool done = consider(p) || fixed > 0.0;  // a fixed mu_dep is one deposition, whatever porosity it gives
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
  if (!done && progress && !(fixed > 0.0)) {
    char line[200];
    std::snprintf(line, sizeof line, "warning: target porosity %.4f not reached within %.4f; best %.4f at mu_dep %.4f",
                  spec.target_porosity, tolerance, best.porosity, best.deposition_friction);
    progress(line);
  }
  best.steps = 0;
  settle_for_handover(chosen, spec, progress, best);
  if (progress && spec.preparation.handover_rms_speed_m_per_s > 0.0) {
    char line[200];
    std::snprintf(line, sizeof line, "hand-over: settled to rms speed %.3g m/s in %llu steps; porosity %.4f", best.handover_rms_speed_m_per_s,
                  static_cast<unsigned long long>(best.steps), best.porosity);
    progress(line);
  }
  best.attempts = attempts;
  best.steps += total_steps;
  best.generator_version = generator_version_of(spec.preparation);
  best.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return best;
}

}  // namespace ugm
