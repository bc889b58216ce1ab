#pragma once
// What every model variant's test checks on the crushing mini experiment (mini_crush: about 100
// 10 mm spheres loaded to 16 kN, many fractures): at its base value the variant shares the base
// model's simulation key and reproduces its run bit for bit.

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "io/simulation.hpp"
#include "tests/test_paths.hpp"

namespace ugm::test {

struct MiniCrush {
  Experiment experiment;
  RunOptions options;
};

inline MiniCrush mini_crush(const std::string& cache_name, std::uint64_t packing_seed, std::uint64_t strength_seed) {
  MiniCrush m{load_experiment((fixtures / "mini_crush").string()), RunOptions{}};
  m.options.cache_dir = std::filesystem::temp_directory_path() / ("ugm_test_cache_" + cache_name);
  m.options.packing_seed = packing_seed;
  m.options.strength_seed = strength_seed;
  return m;
}

inline bool same_run(const RunResult& a, const RunResult& b) {
  if (a.compression.curve.size() != b.compression.curve.size()) return false;
  for (std::size_t k = 0; k < a.compression.curve.size(); ++k)
    if (a.compression.curve[k].force_N != b.compression.curve[k].force_N ||
        a.compression.curve[k].compression_m != b.compression.curve[k].compression_m)
      return false;
  return a.fractures.size() == b.fractures.size() && a.n_fractured == b.n_fractured && a.bg_percent == b.bg_percent &&
         a.retained_after_percent == b.retained_after_percent;
}

// Checks that `at_base` (a variant at its base value) keys and runs as `base`; returns the base run.
inline RunResult check_nests_base_model(const MiniCrush& m, const ModelParameters& base, const ModelParameters& at_base) {
  CHECK(simulation_key(m.experiment, at_base, m.options) == simulation_key(m.experiment, base, m.options));
  const RunResult a = simulate(m.experiment, base, m.options);
  const RunResult b = simulate(m.experiment, at_base, m.options);
  CHECK(same_run(a, b));
  return a;
}

}  // namespace ugm::test
