// Time-step convergence on a real experiment: halving the step moves the mean (over 4 seeds)
// single_20kN compression at 20 kN by less than the seed-to-seed standard deviation.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "io/simulation.hpp"

TEST_CASE("halving the time step moves the 4-seed mean single_20kN compression less than the seed scatter",
          "[simulation][convergence][slow]") {
  const auto experiment = ugm::load_experiment((std::filesystem::path(UGM_TEST_SOURCE_DIR) / ".." / "experiments" / "single_20kN").string());
  ugm::RunOptions options;
  options.cache_dir = std::filesystem::temp_directory_path() / "ugm_test_cache_single_20kN";
  std::vector<double> coarse, fine;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    options.packing_seed = options.strength_seed = seed;
    options.time_step_safety = 0.35;
    coarse.push_back(ugm::simulate(experiment, {}, options).compression.compression_at_peak_m);
    options.time_step_safety = 0.175;
    fine.push_back(ugm::simulate(experiment, {}, options).compression.compression_at_peak_m);
  }
  auto mean = [](const std::vector<double>& v) { double s = 0; for (double x : v) s += x; return s / v.size(); };
  double variance = 0.0;
  for (double x : coarse) variance += (x - mean(coarse)) * (x - mean(coarse)) / (coarse.size() - 1);
  const double shift = std::abs(mean(fine) - mean(coarse));
  std::printf("single_20kN compression at 20 kN: mean %.4f mm (dt) vs %.4f mm (dt/2), seed std %.4f mm\n",
              1e3 * mean(coarse), 1e3 * mean(fine), 1e3 * std::sqrt(variance));
  CHECK(shift < std::sqrt(variance));
}
