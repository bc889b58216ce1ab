// Throughput of the engine on a settled packing under the loading head: particle-steps per second
// with 1 and 2 OpenMP threads, and the machine. By default it reads the very particles LIGGGHTS
// and LAMMPS compress in ../shared/peers/ (D_settled_particles.csv), so the figure stands beside
// theirs in ../shared/peers/RESULTS.md. Not a test.
//
// usage: bench_compression [PACKING.csv] [STEPS]   (also: any packing file of ours)

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "bench/machine_info.hpp"
#include "core/build_version.hpp"
#include "core/dem_system.hpp"
#include "io/packing_store.hpp"
#include "core/seeded_random.hpp"
#include "core/time_step.hpp"
#include "core/weibull_failure.hpp"


int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : "../shared/peers/data/D_settled_particles.csv";
  const long steps = argc > 2 ? std::atol(argv[2]) : 2000;
  const ugm::Packing packing = ugm::read_packing_csv(file);
  std::printf("machine: %s, %u hardware threads; build %s\n", ugm::bench::cpu_model().c_str(), std::thread::hardware_concurrency(),
              ugm::build_version());
  std::printf("packing: %s, %zu particles\n", file.c_str(), packing.radius_m.size());

  double top = 0.0, d_min = 1.0;
  for (std::size_t i = 0; i < packing.radius_m.size(); ++i)
    top = std::max(top, packing.z_m[i] + packing.radius_m[i]), d_min = std::min(d_min, 2 * packing.radius_m[i]);
  const ugm::WeibullFailure failure({300e6, 3.87});
  const ugm::StiffnessReduction weakening(0.3);
  double single_thread_rate = 0.0;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    ugm::Particles particles;
    for (std::size_t i = 0; i < packing.radius_m.size(); ++i) {
      const double r = packing.radius_m[i];
      particles.add(packing.x_m[i], packing.y_m[i], packing.z_m[i], r, 2650.0 * 4.0 / 3.0 * M_PI * r * r * r, 45e9);
    }
    ugm::MaterialParameters material;
    // The head starts 0.1 mm into the top layer and moves down at 20 mm/s, as the peers' D case.
    ugm::DemSystem system(std::move(particles), material, ugm::Mould{0.05, top - 0.1e-3, -20e-3, true},
                          std::min(1e-3, 0.25 * d_min));
    ugm::SeededRandom random(1);
    std::vector<double> quantiles(packing.radius_m.size());
    for (double& u : quantiles) u = random.uniform_open();
    system.enable_failure(failure, weakening, quantiles);
    const auto dt = ugm::stable_time_step(system.particles(), material);
    for (int k = 0; k < 200; ++k) system.step(dt.time_step_s);  // warm up
    const auto start = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) system.step(dt.time_step_s);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = double(packing.radius_m.size()) * steps / seconds;
    if (threads == 1) single_thread_rate = rate;
    std::printf("threads %d: %ld steps of %.3g s (safety %.2f) in %.2f s: %.3g particle-steps/s, %.1f us/step, "
                "%zu contacts, %llu rebuilds, head force %.1f N%s\n",
                threads, steps, dt.time_step_s, dt.safety_factor, seconds, rate, 1e6 * seconds / steps,
                system.contact_count(), static_cast<unsigned long long>(system.neighbour_rebuilds()),
                system.wall_forces().head_N,
                threads == 2 ? (", speed-up " + std::to_string(rate / single_thread_rate).substr(0, 4)).c_str() : "");
  }
  std::printf("peers on this packing (../shared/peers/RESULTS.md, D compress, best): LIGGGHTS 1.07e7 (1 rank), 1.74e7 (2 ranks);"
              " LAMMPS 8.14e6, 1.34e7 particle-steps/s at dt 2.564e-7 s\n");
  return 0;
}
