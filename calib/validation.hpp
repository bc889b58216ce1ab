#pragma once
// Re-validation of a fitted parameter set on held-out experiments (`ugmcalib validate`): K seeds of
// each experiment at the fitted parameters against its measured band, and whether a misfit is
// larger than the fit's parameter uncertainty, the seed scatter and the measured scatter explain.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "calib/calibration.hpp"
#include "calib/fit_file.hpp"
#include "io/experiment.hpp"

namespace ugm {

struct ValidationSpec {
  int seeds = 4;                 // K seed pairs (k, k), as in the fit
  int parallel_seeds = 0;
  RunOptions run;
  bool propagate = true;         // one more K-seed point per propagated parameter (+1 standard error)
  void validate() const;         // throws on K < 1
};

// A misfit set against what explains it: seed scatter of the mean of K, measured scatter of the
// mean of n, and the parameters' covariance through forward differences.
struct MisfitTest {
  double simulated = 0.0, measured = 0.0;
  double seed_sd_of_mean = 0.0, measured_sd_of_mean = 0.0, parameter_sd = 0.0;
  double z() const;              // (simulated - measured) / sqrt(sum of the three variances)
  bool explained() const { return std::abs(z()) <= 2.0; }
  nlohmann::ordered_json to_json() const;
};

// Simulated mean force at the band's compressions: the curve error along the common range.
struct CurveComparison {
  double compared_up_to_mm = 0.0;
  double error_max_percent = 0.0, error_max_at_mm = 0.0, error_max_at_force_kN = 0.0;
  double error_rms_percent = 0.0, error_mean_signed_percent = 0.0;
  double inside_band_percent = 0.0;
  std::size_t points = 0;
  std::vector<double> compression_mm, simulated_mean_kN, measured_mean_kN, measured_min_kN, measured_max_kN;
};
CurveComparison compare_curves(const Experiment& experiment, const std::vector<RunResult>& seeds);

struct ExperimentValidation {
  nlohmann::ordered_json json;   // the `experiments[]` entry of the validation file
  CurveComparison curve;
  std::vector<RunResult> runs;
  int simulated = 0, reused = 0;
};

// Throws std::invalid_argument (before any simulation) for an experiment without measurements.
ExperimentValidation validate_experiment(const RunPlace& database, const Experiment& experiment,
                                         const ModelParameters& parameters, const ParameterUncertainty& uncertainty,
                                         const ValidationSpec& spec, const std::function<void(const std::string&)>& progress = {});

}  // namespace ugm
