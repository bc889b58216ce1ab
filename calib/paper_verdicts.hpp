#pragma once
// The verdicts of `ugmcalib report reproduction`: each finding of the paper (MODEL.md §10) decided
// from measured numbers. The paper speaks in words ("about 10 %", "roughly doubles", "much less");
// each word becomes one named band here, once, so the report renders and the tests check one rule.
// The bands are our reading of the words, not the paper's; results/paper-reproduction.md prints each
// beside its verdict.

#include <string>
#include <vector>

#include "calib/paper_findings.hpp"

namespace ugm::paper_verdict {

// "all cases except dense above 40 kN": the exception of the curve and Bg findings.
inline constexpr double dense_exception_above_kN = 40.0;
bool is_dense_exception(bool graded, double pmax_kN);

// "P_z(u_z) within about 10 %": the rms of the relative error of the seed-mean force over the band
// at most 15 % (a seed mean on the measured mean; 10 % "about" allows half again).
inline constexpr double curve_rms_limit_percent = 15.0;
bool curve_within_about_10_percent(double rms_percent);

// "too stiff, by about 20 % at 50 kN": mean signed force error within 10-30 %.
inline constexpr double too_stiff_low_percent = 10.0, too_stiff_high_percent = 30.0;
bool too_stiff_by_about_20_percent(double mean_signed_error_percent);

// "Bg within 0.5 percentage points, except dense_50kN (1.2)": 0.5 points, and 1.5 for the exception.
inline constexpr double bg_limit_points = 0.5, bg_limit_dense_exception_points = 1.5;
bool bg_within_limit(double simulated_minus_measured_points, bool dense_exception);

// "Bg roughly doubles when Pmax rises by 15 kN": the ratio of Bg within x1.5 to x2.7.
inline constexpr double doubling_low = 1.5, doubling_high = 2.7;
bool roughly_doubles(double bg_ratio);

// "Dense breaks much less than single size": Bg dense / single below 0.7.
inline constexpr double much_less_below_ratio = 0.7;
bool breaks_much_less(double dense_over_single_bg);

// "The ranking of the cases by Bg is the same": the experiment ids in order of Bg, equal.
bool same_ranking(const std::vector<std::string>& simulated_order, const std::vector<std::string>& measured_order);

// "Curves roughly parabolic": the exponent b of P = a u^b within 1.5-2.5.
inline constexpr double parabolic_low = 1.5, parabolic_high = 2.5;
bool roughly_parabolic(double exponent);

// "jumps (about 4 kN for single size); much smaller jumps for dense": the single-size largest drop
// within 2-6 kN, and the dense one (NaN when no dense test) below half of it.
inline constexpr double single_jump_low_kN = 2.0, single_jump_high_kN = 6.0, dense_jump_below_share = 0.5;
bool jumps_as_the_paper(double single_drop_kN, double dense_drop_kN);

// "X controls output Y": X's elasticity larger in size than every other parameter's and distinct
// from zero by 2 standard errors. "barely": below half the controlling parameter's elasticity.
inline constexpr double distinct_from_zero_in_stderr = 2.0;
inline constexpr double barely_below_share = 0.5;
bool controls(const Elasticity& controlling, const std::vector<Elasticity>& others);
bool barely(const Elasticity& effect, const Elasticity& controlling_effect);

// "sigma_w controls the amount of breakage (Bg) and barely the curve".
bool sigma_w_controls_bg(const ParameterSensitivity& sigma_w, const ParameterSensitivity& e, const ParameterSensitivity& cw);

// "Cw controls the curve above about 5 kN and barely Bg": "yes", "no", or "partly: ..." when Cw acts
// above more than below and barely on Bg but E moves that part of the curve more.
std::string cw_controls_upper_curve(const ParameterSensitivity& cw, const ParameterSensitivity& e, const ParameterSensitivity& sigma_w,
                                    double initial_force_kN);

// "Seed scatter of Bg falls about 4x from m = 2 to m = 3.87": the ratio of the two sample sds with
// its 95 % interval (normal seeds: the F distribution on seeds - 1 degrees of freedom each). "yes"
// when the ratio is within x3 to x5, "partly: ..." when it falls and 4 is inside the interval.
inline constexpr double scatter_ratio_paper = 4.0, scatter_ratio_low = 3.0, scatter_ratio_high = 5.0;
struct SdRatio {
  double ratio = 0.0, low = 0.0, high = 0.0;
};
SdRatio sd_ratio_interval(double sd_first, double sd_second, int seeds_each);
std::string scatter_falls_as_the_paper(const SdRatio& r);

// "Fractured particles sit mostly near the top" and "most broken volume comes from the 11.2-16 mm
// fraction": more than half.
inline constexpr double mostly_above_percent = 50.0;
inline constexpr double coarse_fraction_from_mm = 11.2;
bool mostly(double share_percent);

// "Inertial number below 2e-5 at the onset of breakage at the paper's loading rate".
inline constexpr double onset_inertial_limit = 2e-5;
bool quasi_static_at_onset(double inertial_number);

}  // namespace ugm::paper_verdict
