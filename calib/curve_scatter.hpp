#pragma once
// The paper's measure of specimen-to-specimen scatter (section 10 of MODEL.md: "the softest and
// stiffest force-displacement curves deviate from the mean curve by up to 25 %"), computed the
// same way on simulated and on measured curves.
//
// Definition (the paper gives none in detail; decision, issue 14): each curve is its loading path,
// the force at a compression read at its first crossing (calib/measured_band.hpp). On 200 points
// from 0 to the smallest compression at which any of the curves reaches its end (Pmax), the mean
// force F(u) of the curves; the deviation at u is the largest |F_i(u) - F(u)| / F(u) (with three
// curves, that of the softest or the stiffest); the measure is its maximum over the points where
// F(u) >= 20 % of Pmax (below, the seating of the first millimetre dominates the ratio).

#include <optional>
#include <vector>

#include "io/experiment.hpp"

namespace ugm {

struct LoadingCurve {
  std::vector<double> compression_m, force_N;  // the loading path, in order
};

inline constexpr double deviation_from_force_fraction = 0.2;
inline constexpr const char* curve_deviation_definition =
    "largest |F_i(u) - mean F(u)| / mean F(u) over the curves and over u in [0, smallest end of a loading path] where mean F(u) >= 20 % of "
    "Pmax, forces read at the first crossing of u; median, min and max over all triples of the seeds (the paper's three repetitions)";

// Fraction (0.25 = 25 %); none when fewer than 2 curves or the mean never reaches 20 % of Pmax.
std::optional<double> largest_deviation_from_mean(const std::vector<LoadingCurve>& curves, double pmax_N);

struct TripleDeviation {
  double median = 0.0, min = 0.0, max = 0.0;  // fractions
  int triples = 0;
};

// The measure over every triple of the curves (the paper had three repetitions; N seeds give
// N choose 3 triples). None when fewer than 3 curves.
std::optional<TripleDeviation> deviation_over_triples(const std::vector<LoadingCurve>& curves, double pmax_N);

// A measured repetition's loading path: its curve up to the largest force (empty without a curve).
LoadingCurve loading_curve_of(const Repetition& repetition);
// The measure over the repetitions of an experiment that have curves (none: fewer than 3).
std::optional<TripleDeviation> repetitions_deviation(const Experiment& experiment);

}  // namespace ugm
