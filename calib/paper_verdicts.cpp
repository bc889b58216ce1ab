#include "calib/paper_verdicts.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace ugm::paper_verdict {

namespace {
std::string number(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}
bool within(double v, double low, double high) { return v >= low && v <= high; }
}  // namespace

bool is_dense_exception(bool graded, double pmax_kN) { return graded && pmax_kN > dense_exception_above_kN; }

bool curve_within_about_10_percent(double rms_percent) { return rms_percent <= curve_rms_limit_percent; }

bool too_stiff_by_about_20_percent(double e) { return within(e, too_stiff_low_percent, too_stiff_high_percent); }

bool bg_within_limit(double d, bool dense_exception) {
  return std::abs(d) <= (dense_exception ? bg_limit_dense_exception_points : bg_limit_points);
}

bool roughly_doubles(double r) { return within(r, doubling_low, doubling_high); }

bool breaks_much_less(double r) { return r < much_less_below_ratio; }

bool same_ranking(const std::vector<std::string>& a, const std::vector<std::string>& b) { return a == b; }

bool roughly_parabolic(double b) { return within(b, parabolic_low, parabolic_high); }

bool jumps_as_the_paper(double single_drop_kN, double dense_drop_kN) {
  return within(single_drop_kN, single_jump_low_kN, single_jump_high_kN) &&
         (std::isnan(dense_drop_kN) || dense_drop_kN < dense_jump_below_share * single_drop_kN);
}

bool controls(const Elasticity& c, const std::vector<Elasticity>& others) {
  for (const Elasticity& o : others)
    if (!(std::abs(c.value) > std::abs(o.value))) return false;
  return std::abs(c.value) > distinct_from_zero_in_stderr * c.stderr_;
}

bool barely(const Elasticity& effect, const Elasticity& controlling) { return std::abs(effect.value) < barely_below_share * std::abs(controlling.value); }

bool sigma_w_controls_bg(const ParameterSensitivity& s, const ParameterSensitivity& e, const ParameterSensitivity& c) {
  // Bg is the output sigma_w was fitted to, so its size against the others is the test, with no
  // significance asked: a breakage index always moves with strength.
  return std::abs(s.bg.value) > std::abs(e.bg.value) && std::abs(s.bg.value) > std::abs(c.bg.value) && barely(s.upper_stiffness, s.bg);
}

std::string cw_controls_upper_curve(const ParameterSensitivity& c, const ParameterSensitivity& e, const ParameterSensitivity& s, double initial_force_kN) {
  const bool acts_above = std::abs(c.upper_stiffness.value) > std::abs(c.initial_stiffness.value) &&
                          std::abs(c.upper_stiffness.value) > distinct_from_zero_in_stderr * c.upper_stiffness.stderr_;
  if (!(acts_above && barely(c.bg, s.bg))) return "no";
  if (std::abs(e.upper_stiffness.value) > std::abs(c.upper_stiffness.value))
    return "partly: Cw acts above " + number("%g", initial_force_kN) + " kN more than below and barely on Bg, but E moves that part of the curve more";
  return "yes";
}

SdRatio sd_ratio_interval(double sd_first, double sd_second, int seeds_each) {
  if (seeds_each < 2) throw std::invalid_argument("sd ratio: at least 2 seeds each expected, got " + std::to_string(seeds_each));
  const double dof = seeds_each - 1.0;
  const double ratio = sd_first / sd_second;
  return {ratio, ratio / std::sqrt(gsl_cdf_fdist_Pinv(0.975, dof, dof)), ratio / std::sqrt(gsl_cdf_fdist_Pinv(0.025, dof, dof))};
}

std::string scatter_falls_as_the_paper(const SdRatio& r) {
  if (within(r.ratio, scatter_ratio_low, scatter_ratio_high)) return "yes";
  if (r.ratio > 1.0 && within(scatter_ratio_paper, r.low, r.high))
    return "partly: it falls; 4x is inside the interval, the point estimate is " + number("%.1f", r.ratio) + "x";
  return "no";
}

bool mostly(double share_percent) { return share_percent > mostly_above_percent; }

bool quasi_static_at_onset(double inertial_number) { return inertial_number < onset_inertial_limit; }

}  // namespace ugm::paper_verdict
