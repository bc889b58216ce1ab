#pragma once
// How the random seeds scatter a test's answer (`ugmcalib scatter`, the paper's Fig. 13b study):
// N seed pairs at each Weibull modulus m, the mean and spread of Bg, the spread of the force at
// reference compressions, and the measured repetitions' spread beside them.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calib/calibration.hpp"
#include "calib/curve_scatter.hpp"

namespace ugm {

struct ScatterSpec {
  int seeds = 8;
  // The seeds are first_seed .. first_seed + N - 1, so that a study can reuse the packings another
  // made (a dataset's repetitions use 101, 102, ...) and two studies can be told apart.
  std::uint64_t first_seed = 1;
  std::string vary = "both";        // strength: packing seed first, strength the N seeds; packing: the reverse; both: (k, k)
  std::vector<double> m_values;     // empty: the parameter set's own m
  RunOptions run;
  int parallel_seeds = 0;
  void validate() const;            // throws on N < 2, a first seed 0, an unknown `vary`, m <= 0
};

std::vector<SeedPair> scatter_seed_pairs(const std::string& vary, int seeds, std::uint64_t first_seed = 1);

// Pearson correlation of a per-seed descriptor with an outcome over the seeds; none with fewer than
// 3 seeds or when either side does not vary (a descriptor of one packing read over several strength
// seeds differs only in its last bits, relative 1e-9: that is not variation).
std::optional<double> correlation_over_seeds(const std::vector<double>& a, const std::vector<double>& b);

struct ScatterStudy {
  nlohmann::ordered_json json;
  nlohmann::ordered_json anatomy;           // per seed: the preparation descriptors (first m)
  std::vector<LoadingCurve> curves;         // loading paths of the first m, per seed
  int simulated = 0, reused = 0;
  std::vector<std::int64_t> run_ids;
};

ScatterStudy seed_scatter_study(const RunPlace& database, const Experiment& experiment, const ModelParameters& parameters,
                                const ScatterSpec& spec, const std::function<void(const std::string&)>& progress = {});

}  // namespace ugm
