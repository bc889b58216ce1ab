#pragma once
// The calibration objective: how far simulated tests are from measured ones (README, "The
// objective"). Curves are compared by the compression at which each first reaches a set of force
// levels between the preload and Pmax, so two curves that reach Pmax at different compressions
// are still comparable, and a load drop after a level is crossed cannot move that level's value
// (breakage jumps do not fool it). Bg is one more residual. Each residual is scaled by the measured
// scatter of the repetitions (with a floor where a few repetitions happen to agree) and by the
// uncertainty of comparing a mean of n repetitions with a mean of K seeds.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "io/experiment.hpp"
#include "io/simulation.hpp"

namespace ugm {

struct ObjectiveSpec {
  // Force levels as fractions of the way from the preload to Pmax.
  std::vector<double> level_fractions{0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85, 0.95};
  double compression_floor_mm = 0.1;          // the sd of a level is at least this ...
  double compression_floor_relative = 0.05;   // ... and at least this share of its mean
  double bg_floor_percent = 0.15;             // the sd of Bg is at least this ...
  double bg_floor_relative = 0.10;            // ... and at least this share of its mean
  double sieve_floor_percent = 0.3;          // the sd of a sieve's change is at least this ...
  double sieve_floor_relative = 0.10;         // ... and at least this share of its mean
  bool use_curve = true;
  bool use_bg = true;
  // One residual per size class: the change of its retained share (after - before, percent of the
  // specimen) beside Bg, for every class from the coarsest that holds material down to the pan. Bg
  // cannot see where fragments go (it counts the volume that left its class); the sieves can.
  bool use_sieves = false;
  // Only levels at or below this force count (the paper's stage 1 fits E on the initial curve).
  std::optional<double> max_level_kN;
  nlohmann::ordered_json to_json() const;
};

// The objective a fit file records (`objective_definition`, as to_json writes it); a field missing
// keeps its default, a field of the wrong kind or out of range is refused naming `where`.
ObjectiveSpec objective_spec_from_json(const nlohmann::json& j, const std::string& where);

struct MeasuredTargets {
  std::vector<double> levels_N;
  // compression_sd_m and bg_sd_percent are the sds the residual scales use: the repetitions'
  // sample sd floored, and after pool_with_seed_scatter pooled with the seed scatter. What the
  // repetitions alone give is kept apart, so no report calls the pooled number measured.
  std::vector<double> compression_mean_m, compression_sd_m, compression_scale_m;
  std::vector<double> compression_measured_sd_m;  // sample sd of the repetitions (0 with one)
  std::size_t curve_repetitions = 0;
  double bg_mean_percent = 0.0, bg_sd_percent = 0.0, bg_scale_percent = 0.0;
  double bg_measured_sd_percent = 0.0;            // sample sd of the repetitions' Bg (0 with one)
  std::size_t bg_repetitions = 0;
  std::size_t seeds = 1;
  bool pooled = false;
  std::vector<double> compression_seed_sd_m;
  std::vector<std::vector<double>> measured_level_compressions_m;  // per repetition, per level
  // The levels of one curve move together (a soft specimen is soft at every level), so after
  // pooling the curve residuals are whitened with the Cholesky factor L of their covariance:
  // r = L^-1 (u_sim - u_meas). Empty: independent levels with compression_scale_m.
  Eigen::MatrixXd curve_covariance_cholesky;
  double bg_seed_sd_percent = 0.0;
  // With use_sieves: the classes compared (0 the pan, k retained on sieve k - 1), and per class the
  // measured mean change of the retained share, its sds and scale, as for Bg.
  std::vector<std::size_t> sieve_classes;
  std::vector<double> sieve_change_mean_percent, sieve_measured_sd_percent, sieve_sd_percent, sieve_scale_percent;
  std::vector<double> sieve_seed_sd_percent;
  std::vector<double> sieves_mm;
  std::size_t sieve_repetitions = 0;
  double degrees_of_freedom() const;
  nlohmann::ordered_json to_json() const;
};

// Throws (naming the experiment) when it has no measured curves or Bg, or a repetition never
// reaches a level.
MeasuredTargets measured_targets(const Experiment& experiment, const ObjectiveSpec& spec, std::size_t seeds);

// The compression at which a curve (compression, force) first reaches `level_N`, interpolated.
std::optional<double> first_crossing(const std::vector<double>& compression_m, const std::vector<double>& force_N, double level_N);
std::optional<double> first_crossing(const CompressionOutcome& test, double level_N);  // on the loading path
std::optional<double> first_crossing(const RunResult& run, double level_N);
// A simulated test stops at Pmax, so every level below it is crossed; a level it does not reach
// counts at the compression of its peak.
double simulated_compression_at(const RunResult& run, double level_N);

// The change of each size class's retained share (after - before, percent; pan first): of a
// repetition (empty without both sieve analyses) and of a run. The classes the sieves compare: every
// one from the coarsest that any repetition holds material in down to the pan.
std::vector<double> measured_sieve_change_percent(const Repetition& repetition);
std::vector<double> simulated_sieve_change_percent(const RunResult& run);
std::size_t coarsest_sieve_class(const Experiment& experiment);
std::string sieve_class_name(const std::vector<double>& sieves_mm, std::size_t size_class);  // "sieve 8 mm", "sieve pan"

struct Residuals {
  std::vector<double> values;      // curve levels, then Bg, then the sieves
  std::vector<std::string> names;
  // Per residual, the n repetitions behind its measured mean. Its scale is sd sqrt(1/n + 1/K): with
  // unlimited seeds it would be sd sqrt(1/n), so the residual would be sqrt(1 + n/K) times larger.
  // That is what tells a user whether more seeds or more laboratory repetitions narrow a fit.
  std::vector<std::size_t> repetitions;
  double sum_of_squares() const;
};

// Three repetitions give a poor estimate of the specimen-to-specimen scatter, so the scale of each
// residual pools the measured scatter with the seed scatter of the K simulated specimens at one
// parameter point (the fit's start point, fixed for the whole fit so that the objective does not
// move): s^2 = ((n - 1) s_meas^2 + (K - 1) s_sim^2) / (n + K - 2), floored as before. The scale's
// degrees of freedom, n + K - 2, set the t quantile of the reported intervals. The covariance of
// the levels is pooled the same way and shrunk by 30 % towards its diagonal (11 specimens do not
// pin down a 10 x 10 covariance), then whitens the curve residuals.
void pool_with_seed_scatter(MeasuredTargets& targets, const ObjectiveSpec& spec, const std::vector<RunResult>& seeds);

Residuals residuals(const MeasuredTargets& targets, const ObjectiveSpec& spec, const std::vector<RunResult>& seeds);

}  // namespace ugm
