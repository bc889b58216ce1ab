// The peers' Hertz-Mindlin law (core/hertz_mindlin_law.hpp) against closed forms: Hertz's static
// force, Mindlin's tangential spring, the Coulomb cap; and the engine running it: Hertz's collision
// (its duration and largest overlap), a restitution that does not depend on the impact speed (the
// point of damping with d^(1/4)), and a sphere at rest on the plate at Hertz's overlap under mg.

#include <catch2/catch.hpp>

#include <cmath>

#include "core/contact_pair.hpp"
#include "core/dem_system.hpp"
#include "core/hertz_mindlin_law.hpp"
#include "tests/test_materials.hpp"

using Eigen::Vector3d;
using ugm::HertzMindlinLaw;

namespace {
using ugm::test::granite;
using ugm::test::steel;
using ugm::test::z_normal;
using ugm::test::granite_sphere_mass_kg;

ugm::MaterialParameters hertz_material(double restitution) {
  ugm::MaterialParameters m;
  m.contact_model = ugm::ContactModel::hertz_mindlin;
  m.restitution = restitution;
  m.walls = steel;
  m.local_damping = 0.0;
  return m;
}

// Two equal spheres meeting head-on in free space (no gravity, no walls within reach), each at
// `speed` towards the other. Returns the contact's duration, the largest overlap and the speed
// after, at a step of 1/4000 of the contact time.
struct Collision {
  double duration_s, max_overlap_m, speed_after_m_per_s;
};
Collision collide(double radius, double speed, double restitution, double dt) {
  ugm::Particles p;
  p.add(-radius - 1e-6, 0.0, 0.5, radius, granite_sphere_mass_kg(radius), granite.youngs_modulus_Pa);
  p.add(radius + 1e-6, 0.0, 0.5, radius, granite_sphere_mass_kg(radius), granite.youngs_modulus_Pa);
  p.vx = {speed, -speed};
  ugm::MaterialParameters material = hertz_material(restitution);
  material.gravity_m_per_s2 = 0.0;
  ugm::DemSystem system(p, material, ugm::Mould{1.0, 1e9, 0.0, false}, 1e-3);
  Collision c{0.0, 0.0, 0.0};
  for (int s = 0; s < 10000000; ++s) {
    system.step(dt);
    const double overlap = 2 * radius - (system.particles().x[1] - system.particles().x[0]);
    if (overlap > 0) c.duration_s += dt, c.max_overlap_m = std::max(c.max_overlap_m, overlap);
    if (c.duration_s > 0 && overlap < -1e-6) break;
  }
  c.speed_after_m_per_s = system.particles().vx[1];
  return c;
}
}  // namespace

TEST_CASE("Hertz-Mindlin: the static normal force is Hertz's 4/3 E* sqrt(R*) d^1.5", "[hertz_mindlin]") {
  const double r = 4e-3, radius = ugm::effective_radius(r, r);
  const double e_star = ugm::effective_modulus(granite, granite);
  CHECK(e_star == Approx(45e9 / (2 * (1 - 0.15 * 0.15))).epsilon(1e-14));
  const HertzMindlinLaw law(radius, e_star, ugm::effective_shear_modulus(granite, granite), granite_sphere_mass_kg(r) / 2, 0.5, 0.7);
  for (double overlap : {1e-7, 1e-6, 2e-5}) {
    const auto response = law.evaluate(overlap, z_normal, Vector3d::Zero(), 1e-7, Vector3d::Zero());
    CHECK(response.normal_force_N == Approx(4.0 / 3.0 * e_star * std::sqrt(radius) * std::pow(overlap, 1.5)).epsilon(1e-13));
    CHECK(response.tangential_force_N.norm() == 0.0);
  }
}

TEST_CASE("Hertz-Mindlin: G* of granite on granite and on steel, as the peers' RESULTS.md gives it", "[hertz_mindlin]") {
  // ../shared/peers/RESULTS.md: 5.288 GPa particle-particle, 8.572 GPa particle-wall; E* 38.063 GPa on steel.
  CHECK(ugm::effective_shear_modulus(granite, granite) == Approx(5.288e9).epsilon(2e-4));
  CHECK(ugm::effective_shear_modulus(granite, steel) == Approx(8.572e9).epsilon(2e-4));
  CHECK(ugm::effective_modulus(granite, steel) == Approx(38.063e9).epsilon(2e-5));
}

TEST_CASE("Hertz-Mindlin: Mindlin's spring kt = 8 G* sqrt(R* d), capped at mu |F_N|", "[hertz_mindlin]") {
  const double radius = 2e-3, overlap = 5e-6, friction = 0.7;
  const double e_star = ugm::effective_modulus(granite, steel), g_star = ugm::effective_shear_modulus(granite, steel);
  // e = 1: no damping, so the forces are the springs' alone.
  const HertzMindlinLaw law(radius, e_star, g_star, 1e-3, 1.0, friction);
  const double kt = 8.0 * g_star * std::sqrt(radius * overlap);
  const double normal_force = law.kp() * std::pow(overlap, 1.5);
  SECTION("stick: the force is -kt s, s the accumulated tangential displacement, its normal part dropped") {
    const double dt = 1e-6;
    Vector3d shear = Vector3d::Zero();
    const Vector3d velocity(0.02, 0.0, 0.5);  // the normal part moves no spring
    for (int k = 0; k < 3; ++k) shear = law.evaluate(overlap, z_normal, velocity, dt, shear).shear_m;
    const auto response = law.evaluate(overlap, z_normal, velocity, dt, shear);
    CHECK_FALSE(response.sliding);
    CHECK(response.shear_m.x() == Approx(4 * 0.02 * dt).epsilon(1e-13));
    CHECK(response.shear_m.z() == 0.0);
    CHECK(response.tangential_force_N.x() == Approx(-kt * 4 * 0.02 * dt).epsilon(1e-12));
    CHECK(kt * 4 * 0.02 * dt < friction * normal_force);
  }
  SECTION("slide: the force is mu F_N, and the kept shear is shortened to what the spring carries") {
    const Vector3d far(0.0, 3 * friction * normal_force / kt, 0.0);
    const auto response = law.evaluate(overlap, z_normal, Vector3d::Zero(), 1e-7, far);
    CHECK(response.sliding);
    CHECK(response.tangential_force_N.norm() == Approx(friction * normal_force).epsilon(1e-12));
    CHECK(response.tangential_force_N.y() < 0.0);
    CHECK(kt * response.shear_m.norm() == Approx(friction * normal_force).epsilon(1e-12));
  }
}

TEST_CASE("Hertz-Mindlin: a restitution coefficient e outside 0 < e <= 1 is refused", "[hertz_mindlin]") {
  CHECK_THROWS_WITH(ugm::restitution_beta(0.0), Catch::Contains("(0, 1]"));
  CHECK_THROWS_WITH(ugm::restitution_beta(1.5), Catch::Contains("1.5"));
  CHECK(ugm::restitution_beta(1.0) == 0.0);
  CHECK_THROWS_WITH(ugm::DemSystem(ugm::Particles{}, hertz_material(-0.2), ugm::Mould{}, 1e-3), Catch::Contains("-0.2"));
}

TEST_CASE("Hertz-Mindlin in the engine: an undamped collision lasts Hertz's time, reaches his overlap and gives the speed back",
          "[hertz_mindlin][dem]") {
  const double r = 3e-3, speed = 0.5;  // each sphere at 0.5 m/s: 1 m/s of approach
  const double m_star = granite_sphere_mass_kg(r) / 2, radius = r / 2, e_star = ugm::effective_modulus(granite, granite);
  // Hertz: d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), t = 2 (d_max / v) int_0^1 (1 - x^(5/2))^(-1/2) dx,
  // the integral (2/5) B(2/5, 1/2).
  const double approach = 2 * speed;
  const double max_overlap = std::pow(15.0 * m_star * approach * approach / (16.0 * e_star * std::sqrt(radius)), 0.4);
  const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  const double duration = 2.0 * max_overlap / approach * integral;
  const Collision c = collide(r, speed, 1.0, duration / 4000);
  CHECK(c.max_overlap_m == Approx(max_overlap).epsilon(1e-4));
  CHECK(c.duration_s == Approx(duration).epsilon(1e-3));
  CHECK(c.speed_after_m_per_s == Approx(speed).epsilon(1e-5));
}

TEST_CASE("Hertz-Mindlin in the engine: damping with d^(1/4) gives one restitution at any impact speed, e",
          "[hertz_mindlin][dem]") {
  const double r = 3e-3, e = 0.5;
  const double dt = 2e-8;  // about 1/1000 of the faster contact
  const double slow = collide(r, 0.05, e, dt).speed_after_m_per_s / 0.05;
  const double fast = collide(r, 1.0, e, dt).speed_after_m_per_s / 1.0;
  CHECK(slow == Approx(fast).margin(2e-4));
  // The 2 sqrt(5/6) |beta| rule gives back e itself (0.49998 here at both speeds).
  CHECK(slow == Approx(e).margin(1e-3));
}

TEST_CASE("Hertz-Mindlin in the engine: a sphere on the steel plate comes to rest at Hertz's overlap under its weight",
          "[hertz_mindlin][dem][statics]") {
  const double r = 5e-3, m = granite_sphere_mass_kg(r);
  ugm::Particles p;
  p.add(0.0, 0.0, r + 1e-6, r, m, granite.youngs_modulus_Pa);
  const ugm::MaterialParameters material = hertz_material(0.5);
  ugm::DemSystem system(p, material, ugm::Mould{0.05, 1e9, 0.0, false}, 1e-3);
  for (int s = 0; s < 200000; ++s) system.step(2e-7);
  const double kp = 4.0 / 3.0 * ugm::effective_modulus(granite, steel) * std::sqrt(r);
  const double overlap = std::pow(m * material.gravity_m_per_s2 / kp, 2.0 / 3.0);
  CHECK(r - system.particles().z[0] == Approx(overlap).epsilon(1e-6));
  CHECK(system.wall_forces().plate_N == Approx(m * material.gravity_m_per_s2).epsilon(1e-6));
  CHECK(system.elastic_energy_J() == Approx(0.4 * kp * std::pow(overlap, 2.5)).epsilon(1e-5));
}

TEST_CASE("Hertz-Mindlin in the engine: the forces of the peers' contact check, as LIGGGHTS and LAMMPS print them",
          "[hertz_mindlin][dem]") {
  // ../shared/peers/tools/check_contact.sh, no gravity: sphere 1 (d = 13 mm) 10 um into the steel
  // plate, sliding at 1 mm/s; sphere 3 20 um into sphere 2 and sliding over it at 1 mm/s. Both
  // engines print (results/check_contact.txt) the forces before a step and after one of 1e-7 s.
  ugm::Particles p;
  const double r = 6.5e-3, m = granite_sphere_mass_kg(r);
  p.add(0.0, 0.0, 0.00649, r, m, granite.youngs_modulus_Pa);
  p.add(0.03, 0.0, 0.02, r, m, granite.youngs_modulus_Pa);
  p.add(0.03, 0.0, 0.03298, r, m, granite.youngs_modulus_Pa);
  p.vx = {0.001, 0.0, 0.001};
  ugm::MaterialParameters material = hertz_material(0.5);
  material.gravity_m_per_s2 = 0.0;
  ugm::DemSystem system(p, material, ugm::Mould{1.0, 1e9, 0.0, false}, 1e-3);
  system.start_from_current_velocities();  // their velocities are at the present positions
  system.step(1e-7);  // the forces at the start: LIGGGHTS's `run 0`
  CHECK(system.particles().fz[0] == Approx(129.389372305159).epsilon(1e-12));
  CHECK(system.particles().fx[0] == Approx(-0.0908136957996293).epsilon(1e-12));
  CHECK(system.particles().fz[2] == Approx(156.491647475963).epsilon(1e-12));
  CHECK(system.particles().fx[2] == Approx(-0.0504348278120516).epsilon(1e-12));
  system.step(1e-7);  // after one step: `run 1`
  CHECK(system.particles().fz[0] == Approx(129.182196658464).epsilon(1e-12));
  CHECK(system.particles().fx[0] == Approx(-0.0924237247015746).epsilon(1e-12));
  CHECK(system.particles().fz[2] == Approx(156.215534050084).epsilon(1e-12));
  CHECK(system.particles().fx[2] == Approx(-0.0514265841296602).epsilon(1e-12));
}

TEST_CASE("Hertz-Mindlin in the engine: unequal spheres whose tangential damping exceeds mu F_N, as LIGGGHTS prints them",
          "[hertz_mindlin][dem]") {
  // LIGGGHTS-PUBLIC 3.8 (Debian), the materials of ../shared/peers/liggghts/in.common, no gravity:
  // spheres of 5.98 and 3.4572 mm at (0.03, 0, 0.02) and (0.03, 0, 0.02471859), 10 nm into each
  // other, the small one at (1.3, 0.4, -0.1) mm/s. Its tangential damping (1.4 mN) is above
  // mu F_N (0.8 mN): LIGGGHTS caps only the spring. Its printed forces on the small sphere,
  // before a step and after one of 0.1 us (`run 0`, `run 1`):
  ugm::Particles p;
  p.add(0.03, 0.0, 0.02, 0.00299, granite_sphere_mass_kg(0.00299), granite.youngs_modulus_Pa);
  p.add(0.03, 0.0, 0.02471859, 0.0017286, granite_sphere_mass_kg(0.0017286), granite.youngs_modulus_Pa);
  p.vx = {0.0, 0.0013}, p.vy = {0.0, 0.0004}, p.vz = {0.0, -0.0001};
  ugm::MaterialParameters material = hertz_material(0.5);
  material.gravity_m_per_s2 = 0.0;
  ugm::DemSystem system(p, material, ugm::Mould{1.0, 1e9, 0.0, false}, 1e-3);
  system.start_from_current_velocities();
  system.step(1e-7);
  CHECK(system.particles().fx[1] == Approx(-0.00132635171987554).epsilon(1e-12));
  CHECK(system.particles().fy[1] == Approx(-0.000408108221500167).epsilon(1e-12));
  CHECK(system.particles().fz[1] == Approx(0.00112216890145503).epsilon(1e-12));
  system.step(1e-7);
  CHECK(system.particles().fx[1] == Approx(-0.00134346133301576).epsilon(1e-12));
  CHECK(system.particles().fy[1] == Approx(-0.000413372717851002).epsilon(1e-12));
  CHECK(system.particles().fz[1] == Approx(0.00112245823918408).epsilon(1e-12));
}

TEST_CASE("Hertz-Mindlin in the engine: a pair that parts and touches again resumes with its old shear, as LIGGGHTS 3.8 does",
          "[hertz_mindlin][dem]") {
  // LIGGGHTS-PUBLIC 3.8 (Debian) clears a pair's shear only in surfacesClose, which its pair loop
  // never calls at the default contact_distance_factor, and keeps it while the pair stays a
  // neighbour (dem_system.cpp). The deck: the materials of ../shared/peers/liggghts/in.common, no
  // gravity, `neighbor 0.001 bin`, a 6 mm sphere at (0.03, 0, 0.028001) moving at (3, 1, -50)
  // mm/s between two 10 mm spheres at z 0.02 and 0.036002, a thousand times as dense, so that it
  // bounces between them: it touches the lower one over steps 201-759 of 0.1 us, the upper one over
  // 1561-2202 and the lower one again from 3811. Its printed forces on the small sphere (`fix print`,
  // 15 digits) at the new touch, one step later and inside that contact:
  ugm::Particles p;
  const double heavy = 1000.0 * granite_sphere_mass_kg(0.005);
  p.add(0.03, 0.0, 0.02, 0.005, heavy, granite.youngs_modulus_Pa);
  p.add(0.03, 0.0, 0.028001, 0.003, granite_sphere_mass_kg(0.003), granite.youngs_modulus_Pa);
  p.add(0.03, 0.0, 0.036002, 0.005, heavy, granite.youngs_modulus_Pa);
  p.vx = {0.0, 0.003, 0.0}, p.vy = {0.0, 0.001, 0.0}, p.vz = {0.0, -0.05, 0.0};
  ugm::MaterialParameters material = hertz_material(0.5);
  material.gravity_m_per_s2 = 0.0;
  ugm::DemSystem system(p, material, ugm::Mould{1.0, 1e9, 0.0, false}, 1e-3);
  system.start_from_current_velocities();
  long done = 0;
  const auto forces_after = [&](long liggghts_step) {  // our first step is LIGGGHTS's `run 0`
    for (; done <= liggghts_step; ++done) system.step(1e-7);
    return Vector3d(system.particles().fx[1], system.particles().fy[1], system.particles().fz[1]);
  };
  const Vector3d first_end = forces_after(759);
  CHECK(first_end.x() == Approx(0.0025986803166372).epsilon(1e-11));
  CHECK(first_end.z() == Approx(-0.0358210739873473).epsilon(1e-11));
  CHECK(forces_after(760).norm() == 0.0);  // parted
  const Vector3d touch = forces_after(3811);
  CHECK(touch.x() == Approx(-0.000127454202753949).epsilon(1e-11));
  CHECK(touch.y() == Approx(-4.24847342512609e-05).epsilon(1e-11));
  CHECK(touch.z() == Approx(0.0220489704288934).epsilon(1e-11));
  const Vector3d next = forces_after(3812);
  CHECK(next.x() == Approx(8.37883895850623e-05).epsilon(1e-11));
  CHECK(next.y() == Approx(2.79294631950646e-05).epsilon(1e-11));
  CHECK(next.z() == Approx(0.0266078338702718).epsilon(1e-11));
  const Vector3d inside = forces_after(3900);
  CHECK(inside.x() == Approx(0.00208979542479213).epsilon(1e-11));
  CHECK(inside.z() == Approx(0.101586179228225).epsilon(1e-11));
}
