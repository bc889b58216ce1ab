// The simulator end to end on small fixtures: determinism across runs and thread counts, time-step
// convergence, failure on instability, and the packing cache.

#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>
#include <filesystem>

#include "core/loading_protocol.hpp"
#include "io/packing_store.hpp"
#include "tests/test_paths.hpp"
#include "core/porosity.hpp"
#include "io/simulation.hpp"
#include "core/time_step.hpp"

namespace fs = std::filesystem;

namespace {

using ugm::test::fixtures;

fs::path fresh_cache(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ugm_test_cache_" + name);
  fs::remove_all(dir);
  return dir;
}

ugm::RunResult run_mini(const ugm::ModelParameters& parameters, ugm::RunOptions options) {
  const ugm::Experiment experiment = ugm::load_experiment((fixtures / "mini_equal").string());
  return ugm::simulate(experiment, parameters, options);
}

bool identical_curves(const ugm::RunResult& a, const ugm::RunResult& b) {
  if (a.compression.curve.size() != b.compression.curve.size()) return false;
  for (std::size_t k = 0; k < a.compression.curve.size(); ++k)
    if (a.compression.curve[k].force_N != b.compression.curve[k].force_N ||
        a.compression.curve[k].compression_m != b.compression.curve[k].compression_m)
      return false;
  return true;
}

}  // namespace

TEST_CASE("the same seeds give bit-identical runs, with 1 or 2 threads and from the cache", "[simulation][determinism]") {
  ugm::RunOptions options;
  options.cache_dir = fresh_cache("determinism");
  options.packing_seed = 3;
  options.strength_seed = 4;
  ugm::ModelParameters parameters;
  parameters.set("sigma_w_MPa", 150.0);  // weak enough that particles break in this small test
  options.threads = 2;
  const ugm::RunResult first = run_mini(parameters, options);
  CHECK_FALSE(first.packing_from_cache);
  REQUIRE(first.n_fractured > 0);
  const ugm::RunResult again = run_mini(parameters, options);
  CHECK(again.packing_from_cache);
  options.threads = 1;
  const ugm::RunResult one_thread = run_mini(parameters, options);
  omp_set_num_threads(omp_get_num_procs());

  CHECK(identical_curves(first, again));
  CHECK(identical_curves(first, one_thread));
  CHECK(first.bg_percent == again.bg_percent);
  CHECK(first.bg_percent == one_thread.bg_percent);
  CHECK(first.n_fractured == one_thread.n_fractured);
  CHECK(first.compression.steps == one_thread.compression.steps);

  // And a different strength seed is a different specimen.
  options.strength_seed = 5;
  const ugm::RunResult other = run_mini(parameters, options);
  CHECK_FALSE(identical_curves(first, other));
}

TEST_CASE("a packing depends on its spec and seed alone and not on what the cache has seen before", "[simulation][determinism]") {
  // packing-v1 started each deposition from the mu_dep of the last packing cached for the same
  // experiment, so the same seed gave another specimen after a seed that needed several attempts.
  const ugm::Experiment experiment = ugm::load_experiment((fixtures / "mini_equal").string());
  const ugm::ModelParameters parameters;
  const fs::path shared = fresh_cache("history_shared"), alone = fresh_cache("history_alone");
  // A seed whose deposition needed more than one attempt ends at a mu_dep other than the first guess.
  std::uint64_t tuned_seed = 0;
  for (std::uint64_t seed = 1; seed <= 8 && tuned_seed == 0; ++seed)
    if (ugm::obtain_packing(ugm::specimen_for(experiment, parameters, seed), shared).packing.attempts > 1) tuned_seed = seed;
  REQUIRE(tuned_seed != 0);
  const ugm::SpecimenSpec next = ugm::specimen_for(experiment, parameters, 20);
  const ugm::CachedPacking after_others = ugm::obtain_packing(next, shared);
  const ugm::CachedPacking first_in_cache = ugm::obtain_packing(next, alone);
  CHECK_FALSE(after_others.from_cache);
  CHECK_FALSE(first_in_cache.from_cache);
  CHECK(after_others.packing.deposition_friction == first_in_cache.packing.deposition_friction);
  CHECK(after_others.packing.attempts == first_in_cache.packing.attempts);
  CHECK(after_others.packing.x_m == first_in_cache.packing.x_m);
  CHECK(after_others.packing.z_m == first_in_cache.packing.z_m);
}

TEST_CASE("the mini specimen is prepared to its target porosity and loads to Pmax", "[simulation]") {
  ugm::RunOptions options;
  options.cache_dir = fresh_cache("mini");
  const ugm::RunResult r = run_mini({}, options);
  CHECK(std::abs(r.porosity - 0.5) < 0.015);
  CHECK(r.compression.peak_force_N >= 8e3);
  CHECK(r.compression.max_inertial_number < 1e-3);
  CHECK(r.compression.max_inertial_number > 0.0);
  // Curve: starts at the preload, recorded at least every 0.1 mm while loading, ends unloaded.
  REQUIRE(r.compression.curve.size() > 3);
  CHECK(r.compression.curve.front().compression_m == 0.0);
  CHECK(r.compression.curve.front().force_N >= 250.0);
  double previous = 0.0;
  for (const auto& point : r.compression.curve) {
    if (point.unloading) break;
    CHECK(point.compression_m - previous <= 0.1e-3 + 1e-9);
    previous = point.compression_m;
  }
  CHECK(r.compression.curve.back().unloading);
  CHECK(r.compression.curve.back().force_N < 0.01 * 8e3 + 1e-9);
}

TEST_CASE("a lower target inertial number keeps the run below it, and is part of a run's key only where it differs from the default", "[simulation]") {
  ugm::RunOptions options;
  options.cache_dir = fresh_cache("mini_target");
  const ugm::RunResult controlled = run_mini({}, options);
  ugm::RunOptions slower = options;
  slower.target_inertial_number = 0.5 * ugm::default_target_inertial_number;
  const ugm::RunResult slow = run_mini({}, slower);
  // The control overshoots by up to ~1.5x (core/loading_protocol.hpp): below the default's own largest.
  CHECK(slow.compression.max_inertial_number < 1.6 * slower.target_inertial_number);
  CHECK(slow.compression.max_inertial_number < 0.7 * controlled.compression.max_inertial_number);
  CHECK(slow.compression.steps > 1.5 * controlled.compression.steps);
  CHECK(slow.summary_json()["target_inertial_number"] == slower.target_inertial_number);
  CHECK(std::abs(slow.compression.peak_force_N / controlled.compression.peak_force_N - 1.0) < 0.1);

  const ugm::Experiment mini = ugm::load_experiment((fixtures / "mini_equal").string());
  ugm::RunOptions stated = options;
  stated.target_inertial_number = ugm::default_target_inertial_number;
  CHECK(ugm::simulation_key(mini, {}, stated) == ugm::simulation_key(mini, {}, options));
  CHECK(ugm::simulation_key(mini, {}, slower) != ugm::simulation_key(mini, {}, options));
  ugm::RunOptions fixed = options, fixed_slower = slower;
  fixed.speed_mm_per_s = fixed_slower.speed_mm_per_s = 5.0;  // a fixed speed has no target
  CHECK(ugm::simulation_key(mini, {}, fixed) == ugm::simulation_key(mini, {}, fixed_slower));

  for (double bad : {0.0, -1e-4, 9e-4, static_cast<double>(NAN)}) {
    ugm::RunOptions refused = options;
    refused.target_inertial_number = bad;
    CHECK_THROWS_WITH(refused.validate(), Catch::Contains("--target-inertial-number") && Catch::Contains("(0, 0.0008]"));
  }
}

TEST_CASE("halving the time step changes a breakage-free curve by less than 1 % up to its first slip",
          "[simulation][convergence]") {
  ugm::ModelParameters unbreakable;
  unbreakable.set("sigma_w_MPa", 1e9);
  ugm::RunOptions options;
  options.cache_dir = fresh_cache("convergence");
  options.speed_mm_per_s = 20.0;  // the same loading path for both steps
  // On packing-v2's single pour: the integrator's convergence, on a packing whose first contacts
  // hold. The laboratory-like preparation of the 50 mm test mould (4 layers of 25 spheres, one
  // sphere deep each) differs by 1-4 % between the two steps before its first load drop (measured);
  // on single_20kN the time step's effect on the laboratory-like specimens is tested against the
  // seed scatter below.
  options.preparation = ugm::PreparationSpec::legacy();
  const ugm::RunResult coarse = run_mini(unbreakable, options);
  options.time_step_safety = 0.175;
  const ugm::RunResult fine = run_mini(unbreakable, options);
  REQUIRE(coarse.n_fractured == 0);
  REQUIRE(std::abs(fine.compression.time_step_s - 0.5 * coarse.compression.time_step_s) < 1e-12);
  // Up to the first slip: the first drop of the force between records of either curve.
  std::size_t compared = 0;
  for (std::size_t k = 1; k < std::min(coarse.compression.curve.size(), fine.compression.curve.size()); ++k) {
    const auto& c = coarse.compression.curve[k];
    const auto& f = fine.compression.curve[k];
    if (c.unloading || f.unloading) break;
    if (c.force_N < coarse.compression.curve[k - 1].force_N || f.force_N < fine.compression.curve[k - 1].force_N) break;
    // Records fall at slightly different travels; compare at the fine curve's travel by interpolation.
    const auto& c0 = coarse.compression.curve[k - 1];
    const double w = (f.compression_m - c0.compression_m) / (c.compression_m - c0.compression_m);
    const double coarse_force = c0.force_N + w * (c.force_N - c0.force_N);
    INFO("record " << k << " at " << f.compression_m * 1e3 << " mm: " << coarse_force << " N vs " << f.force_N << " N");
    CHECK(std::abs(coarse_force - f.force_N) < 0.01 * f.force_N);
    ++compared;
  }
  CHECK(compared >= 5);
}

TEST_CASE("a run that goes unstable stops with the step, the particle and the likely cause", "[simulation]") {
  ugm::Particles p;
  const double r = 5e-3, m = 2650 * 4.0 / 3.0 * M_PI * r * r * r;
  for (int k = 0; k < 5; ++k) p.add(0.0, 0.0, r + k * 2 * r, r, m, 45e9);
  SECTION("a velocity that is not finite stops the run") {
    p.vz[3] = NAN;
    ugm::DemSystem system(p, ugm::MaterialParameters{}, ugm::Mould{0.05, 1e9, 0.0, false}, 1e-3);
    CHECK_THROWS_WITH(ugm::run_compression(system, ugm::LoadingSpec{}),
                      Catch::Contains("particle ") && Catch::Contains("at step") && Catch::Contains("not finite") &&
                          Catch::Contains("likely cause"));
  }
  SECTION("the diagnosis names a particle outside the mould, and a runaway one") {
    ugm::DemSystem calm(p, ugm::MaterialParameters{}, ugm::Mould{0.05, 1e9, 0.0, false}, 1e-3);
    CHECK_FALSE(ugm::diagnose_instability(calm));
    ugm::Particles outside = p;
    outside.x[2] = 0.2;
    const auto left = ugm::diagnose_instability(ugm::DemSystem(outside, {}, ugm::Mould{0.05, 1e9, 0.0, false}, 1e-3));
    REQUIRE(left);
    CHECK_THAT(*left, Catch::Contains("particle 2") && Catch::Contains("left the mould"));
    ugm::Particles fast = p;
    fast.vx[4] = 2 * ugm::runaway_speed_m_per_s;
    const auto running = ugm::diagnose_instability(ugm::DemSystem(fast, {}, ugm::Mould{0.05, 1e9, 0.0, false}, 1e-3));
    REQUIRE(running);
    CHECK_THAT(*running, Catch::Contains("particle 4") && Catch::Contains("speed"));
  }
}

TEST_CASE("the porosity of a cubic lattice of spheres is 1 - pi/6 in the core", "[porosity]") {
  // Spheres of 5 mm on a 10 mm cubic lattice filling a 200 mm mould far beyond the 0.9 R region.
  ugm::Particles p;
  const double d = 10e-3;
  for (int iz = 0; iz < 6; ++iz)
    for (int iy = -12; iy <= 12; ++iy)
      for (int ix = -12; ix <= 12; ++ix) p.add(ix * d, iy * d, d / 2 + iz * d, d / 2, 1.0, 45e9);
  const auto measured = ugm::measure_porosity(p, 0.1, 0.5);  // region radius 50 mm, inside the lattice
  CHECK(measured.top_m == Approx(6 * d));
  CHECK(measured.porosity == Approx(1.0 - M_PI / 6.0).margin(0.01));
  CHECK(ugm::sphere_volume_inside_cylinder(1.0, 0.0, 0.5) == Approx(4.0 / 3.0 * M_PI - 4.0 / 3.0 * M_PI * std::pow(1 - 0.25, 1.5)).epsilon(1e-6));
}
