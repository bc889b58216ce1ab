// The reproduction report's verdicts on made-up measurements on each side of each band: the rule a
// word of the paper stands for, checked where it turns. No simulation.

#include <catch2/catch.hpp>

#include <cmath>

#include "calib/paper_verdicts.hpp"

namespace v = ugm::paper_verdict;

TEST_CASE("the curve, Bg and load findings turn at their named bands", "[findings]") {
  CHECK(v::is_dense_exception(true, 50.0));
  CHECK_FALSE(v::is_dense_exception(true, 35.0));
  CHECK_FALSE(v::is_dense_exception(false, 50.0));  // single size is never the exception

  CHECK(v::curve_within_about_10_percent(14.9));
  CHECK_FALSE(v::curve_within_about_10_percent(15.1));
  CHECK(v::too_stiff_by_about_20_percent(20.0));
  CHECK_FALSE(v::too_stiff_by_about_20_percent(-20.0));  // too soft is not too stiff
  CHECK_FALSE(v::too_stiff_by_about_20_percent(31.0));

  CHECK(v::bg_within_limit(-0.4, false));
  CHECK_FALSE(v::bg_within_limit(0.6, false));
  CHECK(v::bg_within_limit(1.2, true));  // the paper's own dense_50kN miss
  CHECK_FALSE(v::bg_within_limit(1.6, true));

  CHECK(v::roughly_doubles(2.0));
  CHECK_FALSE(v::roughly_doubles(1.4));
  CHECK_FALSE(v::roughly_doubles(3.0));
  CHECK(v::breaks_much_less(0.5));
  CHECK_FALSE(v::breaks_much_less(0.8));
  CHECK(v::same_ranking({"a", "b"}, {"a", "b"}));
  CHECK_FALSE(v::same_ranking({"a", "b"}, {"b", "a"}));
}

TEST_CASE("the curve shape and jump findings turn at their named bands", "[findings]") {
  CHECK(v::roughly_parabolic(2.0));
  CHECK_FALSE(v::roughly_parabolic(1.2));
  CHECK(v::jumps_as_the_paper(4.0, NAN));   // no dense test: only the single-size jump is asked
  CHECK(v::jumps_as_the_paper(4.0, 1.0));
  CHECK_FALSE(v::jumps_as_the_paper(4.0, 2.5));  // dense jumps not much smaller
  CHECK_FALSE(v::jumps_as_the_paper(1.0, 0.1));  // single-size jumps too small
}

TEST_CASE("which parameter controls which output: size against the others and 2 standard errors from zero", "[findings]") {
  const ugm::Elasticity big{1.0, 0.1}, small{0.2, 0.1}, noisy_big{1.0, 0.6};
  CHECK(v::controls(big, {small, small}));
  CHECK_FALSE(v::controls(small, {big}));
  CHECK_FALSE(v::controls(noisy_big, {small}));  // larger, but not told from zero

  ugm::ParameterSensitivity s, e, c;
  s.bg = {-3.0, 0.2}, e.bg = {0.5, 0.1}, c.bg = {0.2, 0.1};
  s.upper_stiffness = {0.3, 0.1};
  CHECK(v::sigma_w_controls_bg(s, e, c));
  s.upper_stiffness = {2.0, 0.1};  // moves the curve as much as Bg: not "barely"
  CHECK_FALSE(v::sigma_w_controls_bg(s, e, c));

  s.bg = {-3.0, 0.2};
  c.upper_stiffness = {0.8, 0.1}, c.initial_stiffness = {0.1, 0.1}, c.bg = {0.2, 0.1};
  e.upper_stiffness = {0.5, 0.1};
  CHECK(v::cw_controls_upper_curve(c, e, s, 5.0) == "yes");
  e.upper_stiffness = {1.5, 0.1};
  CHECK(v::cw_controls_upper_curve(c, e, s, 5.0).rfind("partly", 0) == 0);
  c.bg = {2.0, 0.1};  // Cw moves Bg: no
  CHECK(v::cw_controls_upper_curve(c, e, s, 5.0) == "no");
}

TEST_CASE("the seed-scatter ratio and its F interval", "[findings]") {
  const v::SdRatio r = v::sd_ratio_interval(0.8, 0.2, 8);
  CHECK(r.ratio == Approx(4.0));
  CHECK(r.low < 4.0);
  CHECK(r.high > 4.0);
  // Equal tails on 7 and 7 degrees of freedom: the interval is symmetric in log.
  CHECK(std::log(r.high / r.ratio) == Approx(std::log(r.ratio / r.low)));
  CHECK(v::scatter_falls_as_the_paper(r) == "yes");
  const v::SdRatio wide = v::sd_ratio_interval(0.4, 0.2, 4);  // x2 with 4 seeds: 4 is still inside
  CHECK(v::scatter_falls_as_the_paper(wide).rfind("partly", 0) == 0);
  const v::SdRatio rising = v::sd_ratio_interval(0.2, 0.4, 4);
  CHECK(v::scatter_falls_as_the_paper(rising) == "no");
  CHECK_THROWS_AS(v::sd_ratio_interval(1.0, 1.0, 1), std::invalid_argument);
}

TEST_CASE("where particles break and how fast: more than half, and the onset's inertial number", "[findings]") {
  CHECK(v::mostly(60.0));
  CHECK_FALSE(v::mostly(50.0));
  CHECK(v::quasi_static_at_onset(1e-5));
  CHECK_FALSE(v::quasi_static_at_onset(3e-5));
}
