// Throughput of the contact laws alone: nanoseconds per normal + tangential evaluation over a
// stream of contacts in all regimes. Prints the machine it ran on. Not a test.

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/machine_info.hpp"
#include "core/build_version.hpp"
#include "core/contact_pair.hpp"
#include "core/normal_law.hpp"
#include "core/seeded_random.hpp"
#include "core/tangential_law.hpp"
#include "core/weibull_failure.hpp"


int main() {
  const ugm::ElasticSolid granite{45e9, 0.15};
  const double e_eff = ugm::effective_modulus(granite, granite);
  constexpr std::size_t contacts = 100000;
  constexpr int sweeps = 50;

  ugm::SeededRandom random(1);
  std::vector<ugm::NormalLaw> laws;
  std::vector<double> overlap(contacts);
  std::vector<ugm::NormalHistory> normal_history(contacts);
  std::vector<ugm::TangentialHistory> tangential_history(contacts);
  laws.reserve(contacts);
  for (std::size_t i = 0; i < contacts; ++i) {
    laws.emplace_back(ugm::effective_radius(1e-3 + 7e-3 * random.uniform_open(), 1e-3 + 7e-3 * random.uniform_open()),
                      e_eff);
    overlap[i] = 2.0 * laws.back().plastic_overlap_m() * random.uniform_open();
  }
  const ugm::TangentialLaw tangential(0.15, 0.7);
  const ugm::WeibullFailure failure({300e6, 3.87});
  const Eigen::Vector3d normal(0, 0, 1), slip(1e-8, 2e-8, 0);

  double checksum = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    // Overlaps rise and fall so both branches of the normal law are taken.
    const double scale = 1.0 + 0.3 * ((sweep % 10) < 5 ? (sweep % 5) : (5 - sweep % 5)) / 5.0;
    for (std::size_t i = 0; i < contacts; ++i) {
      const auto n = laws[i].evaluate(overlap[i] * scale, normal_history[i]);
      normal_history[i] = n.history;
      const auto t = tangential.update(tangential_history[i], normal, slip, laws[i].kp_two_thirds(), n.force_N);
      tangential_history[i] = t.history;
      checksum += n.force_N + t.history.force_N.x();
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double evaluations = double(contacts) * sweeps;
  std::printf("machine: %s, %u hardware threads\n", ugm::bench::cpu_model().c_str(), std::thread::hardware_concurrency());
  std::printf("build: %s\n", ugm::build_version());
  std::printf("normal+tangential contact evaluations: %.0f in %.3f s = %.1f ns each (%.3g per s, one thread)\n",
              evaluations, seconds, 1e9 * seconds / evaluations, evaluations / seconds);
  std::printf("checksum %.6e\n", checksum);

  const auto w_start = std::chrono::steady_clock::now();
  double w_sum = 0.0;
  for (std::size_t i = 0; i < contacts; ++i) w_sum += failure.critical_force_N(0.5, laws[i].effective_radius_m());
  const double w_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - w_start).count();
  std::printf("critical force evaluations: %.1f ns each (checksum %.6e)\n", 1e9 * w_seconds / contacts, w_sum);
  return 0;
}
