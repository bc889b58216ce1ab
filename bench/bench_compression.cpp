// Throughput of the engine on a settled packing under the loading head: particle-steps per second
// with 1 and 2 OpenMP threads, and the machine. By default it reads the very particles LIGGGHTS
// and LAMMPS compress in ../shared/peers/ (D_settled_particles.csv), so the figure stands beside
// theirs in ../shared/peers/RESULTS.md. Not a test.
//
// usage: bench_compression [PACKING.csv] [STEPS] [THREADS,...] [ROUNDS] [SKIN_MM]   (also: any packing
//        file of ours; defaults 2000 steps, threads 1,2,2a, 5 rounds, the skin of a compression test;
//        speed-ups are against the first count).
//        A count N is a fixed team of N threads; Na lets the engine fall back to one thread while
//        that measures faster, as every run does (core/thread_tuner.hpp). For the busy-machine
//        figure run it beside a process that keeps one core busy: `yes > /dev/null & bench_compression; kill %1`.

#include <algorithm>
#include <chrono>
#include <memory>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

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
  const int repeats = argc > 4 ? std::atoi(argv[4]) : 5;
  if (repeats < 1) {
    std::fprintf(stderr, "bench_compression: rounds %s: a whole number >= 1 expected\n", argv[4]);
    return 2;
  }
  struct ThreadChoice {
    int threads;
    bool adaptive;
    std::string label;
  };
  std::vector<ThreadChoice> thread_counts;
  for (std::string list = argc > 3 ? argv[3] : "1,2,2a"; !list.empty();) {
    const std::size_t comma = list.find(',');
    const std::string token = list.substr(0, comma);
    list = comma == std::string::npos ? "" : list.substr(comma + 1);
    const bool adaptive = !token.empty() && token.back() == 'a';
    const int threads = std::atoi(token.c_str());
    if (threads < 1 || token.find_first_not_of("0123456789a") != std::string::npos || token.find('a') < token.size() - 1) {
      std::fprintf(stderr, "bench_compression: thread count '%s' in '%s': N or Na (N >= 1) expected\n", token.c_str(), argv[3]);
      return 2;
    }
    thread_counts.push_back({threads, adaptive, std::to_string(threads) + (adaptive ? " adaptive" : "")});
  }
  const double skin_mm = argc > 5 ? std::atof(argv[5]) : 0.0;
  if (argc > 5 && !(skin_mm > 0.0)) {
    std::fprintf(stderr, "bench_compression: skin %s mm: a positive number expected\n", argv[5]);
    return 2;
  }
  const ugm::Packing packing = ugm::read_packing_csv(file);
  std::printf("machine: %s, %u hardware threads; build %s\n", ugm::bench::cpu_model().c_str(), std::thread::hardware_concurrency(),
              ugm::build_version());
  std::printf("packing: %s, %zu particles\n", file.c_str(), packing.radius_m.size());

  double top = 0.0, d_min = 1.0;
  for (std::size_t i = 0; i < packing.radius_m.size(); ++i)
    top = std::max(top, packing.z_m[i] + packing.radius_m[i]), d_min = std::min(d_min, 2 * packing.radius_m[i]);
  const ugm::WeibullFailure failure({300e6, 3.87});
  const ugm::StiffnessReduction weakening(0.3);
  // One system per thread count, stepped in turn, `repeats` rounds of `steps` steps: the rounds of
  // each count are interleaved with the others', so the machine's drift (this VM's speed wanders by
  // 30 % within a minute) falls on all alike. Best and median of the rounds are printed.
  struct Case {
    ThreadChoice threads;
    std::unique_ptr<ugm::DemSystem> system;
    double dt_s;
    std::vector<double> seconds;
  };
  std::vector<Case> cases;
  for (const ThreadChoice& threads : thread_counts) {
    ugm::Particles particles;
    for (std::size_t i = 0; i < packing.radius_m.size(); ++i) {
      const double r = packing.radius_m[i];
      particles.add(packing.x_m[i], packing.y_m[i], packing.z_m[i], r, 2650.0 * 4.0 / 3.0 * M_PI * r * r * r, 45e9);
    }
    ugm::MaterialParameters material;
    // The head starts 0.1 mm into the top layer and moves down at 20 mm/s, as the peers' D case.
    auto system = std::make_unique<ugm::DemSystem>(std::move(particles), material, ugm::Mould{0.05, top - 0.1e-3, -20e-3, true},
                                                   skin_mm > 0.0 ? 1e-3 * skin_mm : ugm::creeping_skin_m(d_min));
    ugm::SeededRandom random(1);
    std::vector<double> quantiles(packing.radius_m.size());
    for (double& u : quantiles) u = random.uniform_open();
    system->enable_failure(failure, weakening, quantiles);
    system->set_threads(threads.threads, threads.adaptive);
    const auto dt = ugm::stable_time_step(system->particles(), material);
    if (cases.empty())
      std::printf("time step %.3g s (safety %.2f); skin %.3g mm; %d rounds of %ld steps per thread count, interleaved\n", dt.time_step_s,
                  dt.safety_factor, 1e3 * system->skin_m(), repeats, steps);
    for (int k = 0; k < 200; ++k) system->step(dt.time_step_s);  // warm up
    cases.push_back({threads, std::move(system), dt.time_step_s, {}});
  }
  for (int round = 0; round < repeats; ++round)
    for (Case& c : cases) {
      // The last case's idle workers spin on for a while: let them sleep, so no case starts disturbed.
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      const auto start = std::chrono::steady_clock::now();
      for (long k = 0; k < steps; ++k) c.system->step(c.dt_s);
      c.seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
  const double n = double(packing.radius_m.size());
  double first_best = 0.0, first_median = 0.0;
  for (Case& c : cases) {
    std::sort(c.seconds.begin(), c.seconds.end());
    const double best = n * steps / c.seconds.front(), median = n * steps / c.seconds[c.seconds.size() / 2];
    if (first_best == 0.0) first_best = best, first_median = median;
    std::printf("threads %s: particle-steps/s best %.3g, median %.3g (%.1f us/step best); %zu contacts, %zu candidate pairs, %llu rebuilds, head force %.1f N",
                c.threads.label.c_str(), best, median, 1e6 * c.seconds.front() / steps, c.system->contact_count(), c.system->candidate_pair_count(),
                static_cast<unsigned long long>(c.system->neighbour_rebuilds()), c.system->wall_forces().head_N);
    if (c.threads.adaptive)
      std::printf("; one thread chosen in %d of %d probes, the team given up between probes %d times", c.system->thread_tuner().chose_one(),
                  c.system->thread_tuner().decisions(), c.system->thread_tuner().gave_up_team());
    if (&c != &cases.front())
      std::printf("; against %s: x%.2f best, x%.2f median", cases.front().threads.label.c_str(), best / first_best, median / first_median);
    std::printf("\n");
  }
  std::printf("peers on this packing (../shared/peers/RESULTS.md, D compress, best): LIGGGHTS 1.07e7 (1 rank), 1.74e7 (2 ranks);"
              " LAMMPS 8.14e6, 1.34e7 particle-steps/s at dt 2.564e-7 s\n");
  return 0;
}
