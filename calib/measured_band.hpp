#pragma once
// The band of an experiment's repetitions: their curves on one common compression grid (mean,
// min, max and standard deviation of the force at each compression) and the mean and spread of Bg.
// Calibration residuals, validation and reports read measured data through this.

#include <cstddef>
#include <optional>
#include <vector>

#include "io/experiment.hpp"

namespace ugm {

struct BandPoint {
  double compression_m;
  double mean_force_N, min_force_N, max_force_N, stddev_force_N;  // sample standard deviation (n - 1)
  std::size_t count;                                              // repetitions that reach this compression
};

struct BgSpread {
  std::size_t count = 0;
  double mean_percent = 0.0, min_percent = 0.0, max_percent = 0.0, stddev_percent = 0.0;
};

struct MeasuredBand {
  std::vector<BandPoint> points;
  BgSpread bg;
};

// y at the first sample where x reaches `at`, linear from the sample before; none if x never
// reaches it. A curve's force at a compression, read on its loading path.
std::optional<double> value_at_first_reach(const std::vector<double>& x, const std::vector<double>& y, double at);

// Force of a measured curve at compression u: linear between the samples around the first sample
// at or beyond u (a compliance-corrected curve may step back a little at a load drop; the first
// crossing is the loading path). None beyond the last sample.
std::optional<double> force_at_compression(const Repetition& repetition, double compression_m);

// The grid runs from 0 in steps of `step_m` up to the largest compression any repetition reaches;
// each point holds the repetitions that reach it (count says how many).
MeasuredBand measured_band(const Experiment& experiment, double step_m = 0.05e-3);

BgSpread bg_spread(const std::vector<double>& bg_percent);

}  // namespace ugm
