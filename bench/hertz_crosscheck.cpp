// Our engine in the peers' Hertz-Mindlin mode on their settled D packing, set up as LIGGGHTS's
// ../shared/peers/liggghts/in.D_compress: granite spheres (45 GPa, 0.15, 2650 kg/m^3) in a steel
// mould (200 GPa, 0.3), e = 0.5, mu = 0.7 everywhere, rotations locked, gravity, no local damping,
// the head starting at the highest sphere top and moving down at 20 mm/s, at their time step.
// Prints the head force every RECORD steps as CSV (the same columns as LIGGGHTS's record, in mm and
// N), so bench/compare_liggghts_hertz.sh can set the two side by side. Not a test.
//
// usage: hertz_crosscheck [PACKING.csv] [TRAVEL_MM] [RECORD_STEPS] [THREADS] [NUDGE_M]
//                         [POSITIONS_EVERY POSITIONS_FILE]
//        (defaults: the peers' D_settled_particles.csv, 0.3 mm, 975 steps = 5 um, 2 threads, 0)
//        NUDGE_M moves every sphere by that much along x, to and fro by its index: runs nudged by
//        1e-15 m (some hundred units of the last place, as two codes' rounding) or 1e-12 m show how
//        far the trajectory amplifies differences no measurement could see.
//        POSITIONS_EVERY > 0 writes every sphere's position to POSITIONS_FILE after each that many
//        steps ("STEP k", then "id x y z" to 17 digits, ids in the packing's order from 1), the
//        steps counted as LIGGGHTS counts them (bench/trace_liggghts_hertz.sh).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "bench/machine_info.hpp"
#include "core/build_version.hpp"
#include "core/dem_system.hpp"
#include "io/packing_store.hpp"

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : "../shared/peers/data/D_settled_particles.csv";
  const double travel_mm = argc > 2 ? std::atof(argv[2]) : 0.3;
  const long record_steps = argc > 3 ? std::atol(argv[3]) : 975;
  const int threads = argc > 4 ? std::atoi(argv[4]) : 2;
  const double nudge_m = argc > 5 ? std::atof(argv[5]) : 0.0;
  const long positions_every = argc > 6 ? std::atol(argv[6]) : 0;
  if (!(travel_mm > 0.0 && travel_mm <= 20.0) || record_steps < 1 || threads < 1 || !(std::abs(nudge_m) < 1e-6) || positions_every < 0 ||
      (positions_every > 0 && argc < 8)) {
    std::fprintf(stderr, "hertz_crosscheck: TRAVEL_MM in (0, 20], RECORD_STEPS >= 1, THREADS >= 1, |NUDGE_M| < 1e-6 and POSITIONS_EVERY >= 0 "
                         "(with a POSITIONS_FILE) expected\n");
    return 2;
  }
  std::FILE* positions = nullptr;
  if (positions_every > 0 && !(positions = std::fopen(argv[7], "w"))) {
    std::fprintf(stderr, "hertz_crosscheck: cannot write POSITIONS_FILE %s\n", argv[7]);
    return 2;
  }
  // The peers' step: 0.19983 of Rayleigh's for the smallest sphere, so that 0.1 mm is 19 500 steps.
  const double dt_s = 2.5641025641025641e-07, head_speed_m_per_s = 0.02;
  const long steps = std::lround(travel_mm * 1e-3 / (head_speed_m_per_s * dt_s));

  const ugm::Packing packing = ugm::read_packing_csv(file);
  ugm::Particles particles;
  double top = 0.0, d_min = 1.0;
  for (std::size_t i = 0; i < packing.radius_m.size(); ++i) {
    const double r = packing.radius_m[i];
    particles.add(packing.x_m[i] + (i % 2 ? -nudge_m : nudge_m), packing.y_m[i], packing.z_m[i], r, 2650.0 * 4.0 / 3.0 * M_PI * r * r * r, 45e9);
    top = std::max(top, packing.z_m[i] + r), d_min = std::min(d_min, 2 * r);
  }
  ugm::MaterialParameters material;
  material.contact_model = ugm::ContactModel::hertz_mindlin;
  material.restitution = 0.5;
  material.walls = {200e9, 0.3};
  material.friction = material.wall_friction = 0.7;
  material.local_damping = 0.0;
  ugm::DemSystem system(std::move(particles), material, ugm::Mould{0.05, top, -head_speed_m_per_s, true},
                        1e-3);  // in.common: `neighbor 0.001 bin`, so the same pairs keep their history (dem_system.cpp)
  system.set_threads(threads, true);
  system.start_from_current_velocities();  // as the peers' velocity Verlet starts

  std::printf("# machine: %s, %u hardware threads; build %s\n", ugm::bench::cpu_model().c_str(),
              std::thread::hardware_concurrency(), ugm::build_version());
  std::printf("# %s: %zu spheres, head from %.6f mm at 20 mm/s, dt %.10g s, %ld steps, %d threads, nudge %g m\n", file.c_str(),
              packing.radius_m.size(), 1e3 * top, dt_s, steps, threads, nudge_m);
  std::printf("displacement_mm,force_N,force_avg_interval_N\n");
  const auto start = std::chrono::steady_clock::now();
  double interval_sum = 0.0;
  for (long k = 1; k <= steps + 1; ++k) {
    system.step(dt_s);
    // Step k's forces were taken with the head at k - 1 steps of travel (the move follows them);
    // LIGGGHTS moves the head first, so its step k - 1 is the same instant (and our first step is
    // its `run 0`, outside its averages).
    if (k > 1) interval_sum += system.wall_forces().head_N;
    if (k % record_steps == 1 % record_steps && k > 1) {
      const double displacement_mm = 1e3 * head_speed_m_per_s * dt_s * double(k - 1);
      std::printf("%.4f,%.9g,%.9g\n", displacement_mm, system.wall_forces().head_N, interval_sum / double(record_steps));
      interval_sum = 0.0;
    }
    // After our step k the spheres are where LIGGGHTS has them after its step k: our step takes
    // the forces and then moves, LIGGGHTS's moves and then takes them (its `run 0` took the first).
    if (positions && k % positions_every == 0) {
      const ugm::Particles& p = system.particles();
      std::fprintf(positions, "STEP %ld\n", k);
      for (std::size_t i = 0; i < p.size(); ++i) std::fprintf(positions, "%zu %.17g %.17g %.17g\n", i + 1, p.x[i], p.y[i], p.z[i]);
    }
  }
  if (positions && std::fclose(positions) != 0) {
    std::fprintf(stderr, "hertz_crosscheck: writing POSITIONS_FILE %s failed\n", argv[7]);
    return 1;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("# %.1f s, %.3g particle-steps/s, %llu neighbour rebuilds, %zu contacts at the end\n", seconds,
              double(packing.radius_m.size()) * double(steps) / seconds,
              static_cast<unsigned long long>(system.neighbour_rebuilds()), system.contact_count());
  return 0;
}
