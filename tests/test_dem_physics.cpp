// The engine against closed-form results: statics under gravity, an elastic collision, and the
// energy balance of a closed box.

#include <catch2/catch.hpp>

#include <cmath>

#include "core/dem_system.hpp"
#include "core/seeded_random.hpp"
#include "core/time_step.hpp"
#include "tests/test_materials.hpp"

using ugm::DemSystem;
using ugm::Particles;

namespace {
constexpr double modulus = 45e9;
using ugm::test::granite_sphere_mass_kg;

ugm::Mould open_mould() { return ugm::Mould{0.05, 1e9, 0.0, false}; }

void settle(DemSystem& system, double dt, int steps) {
  for (int s = 0; s < steps; ++s) system.step(dt);
}
}  // namespace

TEST_CASE("a sphere resting on the plate carries mg", "[dem][statics]") {
  Particles p;
  const double r = 6.5e-3;
  p.add(0.0, 0.0, r + 1e-5, r, granite_sphere_mass_kg(r), modulus);
  ugm::MaterialParameters material;
  material.local_damping = 0.7;
  DemSystem system(p, material, open_mould(), 1e-3);
  const double dt = ugm::stable_time_step(system.particles(), material).time_step_s;
  settle(system, dt, 20000);
  const double weight = granite_sphere_mass_kg(r) * material.gravity_m_per_s2;
  CHECK(system.wall_forces().plate_N == Approx(weight).epsilon(1e-6));
  CHECK(std::abs(system.particles().vz[0]) < 1e-9);
}

TEST_CASE("a column of equal spheres carries the weight above each contact", "[dem][statics]") {
  Particles p;
  const double r = 6.5e-3;
  const int count = 6;
  for (int k = 0; k < count; ++k) p.add(0.0, 0.0, r + k * (2 * r + 1e-5), r, granite_sphere_mass_kg(r), modulus);
  ugm::MaterialParameters material;
  material.local_damping = 0.7;
  DemSystem system(p, material, open_mould(), 1e-3);
  const double dt = ugm::stable_time_step(system.particles(), material).time_step_s;
  settle(system, dt, 40000);
  const double weight = granite_sphere_mass_kg(r) * material.gravity_m_per_s2;
  CHECK(system.wall_forces().plate_N == Approx(count * weight).epsilon(1e-6));
  const auto forces = system.pair_forces();
  REQUIRE(forces.size() == count - 1);
  for (const auto& f : forces) {
    const int above = count - 1 - static_cast<int>(f.i);  // pairs (k, k+1): spheres k+1.. rest on it
    INFO("contact " << f.i << "-" << f.j);
    CHECK(f.normal_force_N == Approx(above * weight).epsilon(1e-6));
  }
}

TEST_CASE("a head-on collision in the elastic range conserves energy", "[dem][energy]") {
  Particles p;
  const double r = 6.5e-3, v = 0.025;
  p.add(0.0, 0.0, 0.1, r, granite_sphere_mass_kg(r), modulus);
  p.add(2 * r + 1e-6, 0.0, 0.1, r, granite_sphere_mass_kg(r), modulus);
  p.vx[0] = v, p.vx[1] = -v;
  ugm::MaterialParameters material;
  material.local_damping = 0.0;
  material.gravity_m_per_s2 = 0.0;
  DemSystem system(p, material, open_mould(), 1e-3);
  const double dt = 0.05 * ugm::stable_time_step(system.particles(), material).time_step_s;
  const double before = system.kinetic_energy_J();
  double deepest = 0.0;
  for (int s = 0; s < 200000 && !(system.particles().vx[0] < 0 && system.pair_forces().empty() &&
                                  system.particles().x[1] - system.particles().x[0] > 2 * r + 1e-6);
       ++s) {
    system.step(dt);
    deepest = std::max(deepest, 2 * r - (system.particles().x[1] - system.particles().x[0]));
  }
  // Overlap stays where the law is reversible (h_p <= 0), so the collision must be elastic.
  INFO("deepest overlap " << deepest << " m");
  REQUIRE(deepest > 0.0);
  CHECK(system.kinetic_energy_J() == Approx(before).epsilon(1e-4));
  CHECK(system.particles().vx[0] == Approx(-v).epsilon(1e-3));
}

TEST_CASE("total energy never grows without external work in a closed box", "[dem][energy]") {
  Particles p;
  ugm::SeededRandom random(5);
  const double r = 5e-3;
  // A loose lattice of spheres with random velocities, head fixed on top: nothing does work.
  for (int k = 0; k < 60; ++k) {
    const int ix = k % 4, iy = (k / 4) % 4, iz = k / 16;
    p.add(-0.024 + 0.016 * ix, -0.024 + 0.016 * iy, 0.01 + 0.016 * iz, r, granite_sphere_mass_kg(r), modulus);
    p.vx.back() = 0.5 * (random.uniform_open() - 0.5);
    p.vy.back() = 0.5 * (random.uniform_open() - 0.5);
    p.vz.back() = 0.5 * (random.uniform_open() - 0.5);
  }
  ugm::Mould mould{0.05, 0.075, 0.0, true};
  ugm::MaterialParameters material;
  material.local_damping = 0.0;
  DemSystem system(p, material, mould, 1e-3);
  const double dt = ugm::stable_time_step(system.particles(), material).time_step_s;
  auto total = [&] { return system.kinetic_energy_J() + system.gravitational_energy_J() + system.elastic_energy_J(); };
  const double start = total();
  double highest = start;
  for (int s = 0; s < 60000; ++s) {
    system.step(dt);
    if (s % 100 == 0) highest = std::max(highest, total());
  }
  INFO("start " << start << " J, highest " << highest << " J, end " << total() << " J");
  CHECK(highest <= start * (1 + 1e-3));
  CHECK(total() < start);  // collisions with friction and plasticity dissipate
  CHECK(system.contact_count() > 0);
}

TEST_CASE("local damping leaves a force-free flight alone, and the settling drag decays it as exp(-c t)", "[dem][damping]") {
  // Why the drag exists: Cundall's local damping acts through the unbalanced force, so a sphere
  // crossing a void with no force on it keeps its speed.
  Particles p;
  const double r = 1e-3;
  p.add(0.0, 0.0, 0.02, r, granite_sphere_mass_kg(r), modulus);
  p.vx[0] = 0.5;
  p.vy[0] = -0.2;
  ugm::MaterialParameters material;
  material.local_damping = 0.7;
  material.gravity_m_per_s2 = 0.0;
  const double dt = 1e-6;
  const int steps = 2000;
  DemSystem undragged(p, material, open_mould(), 1e-3);
  settle(undragged, dt, steps);
  CHECK(undragged.particles().vx[0] == 0.5);
  CHECK(undragged.particles().vy[0] == -0.2);

  DemSystem dragged(p, material, open_mould(), 1e-3);
  const double drag_per_s = 300.0;
  dragged.set_settling_drag(drag_per_s);
  settle(dragged, dt, steps);
  const double kept = std::exp(-drag_per_s * steps * dt);
  CHECK(dragged.particles().vx[0] == Approx(0.5 * kept).epsilon(1e-12));
  CHECK(dragged.particles().vy[0] == Approx(-0.2 * kept).epsilon(1e-12));
  // The path: x(t) = v0 (1 - exp(-c t)) / c, up to the leapfrog's offset of half a step (c dt / 2).
  const double travelled = 0.5 * (1.0 - kept) / drag_per_s;
  CHECK(dragged.particles().x[0] == Approx(travelled).epsilon(drag_per_s * dt));
  CHECK(std::abs(dragged.particles().x[0] - travelled) > 0.1 * drag_per_s * dt * travelled);  // the offset is there
}
