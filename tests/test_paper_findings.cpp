// The measures behind the paper-reproduction report: closed forms on made-up curves, and
// consistency with the run they are taken from (the breakage history ends at the run's Bg, the
// specimen's size classes are the run's own sieve analysis).

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "calib/paper_findings.hpp"
#include "io/experiment.hpp"

#include "tests/test_paths.hpp"

namespace fs = std::filesystem;
using ugm::test::fixtures;

namespace {
// P = a u^b sampled every 0.05 mm to `peak_N`, with one drop of `drop_N` halfway.
ugm::CompressionOutcome power_curve(double a, double b, double peak_N, double drop_N) {
  ugm::CompressionOutcome c;
  double u = 0.0, t = 0.0;
  bool dropped = false;
  for (;;) {
    double f = a * std::pow(u, b);
    if (!dropped && f > 0.5 * peak_N) {
      c.curve.push_back({u, f - drop_N, t, 1e-4, 1e-3, 1, false});
      dropped = true;
    } else {
      c.curve.push_back({u, f, t, 1e-4, 1e-3, 0, false});
    }
    if (f >= peak_N) break;
    u += 0.05e-3, t += 0.05;
  }
  c.peak_force_N = c.curve.back().force_N;
  c.compression_at_peak_m = c.curve.back().compression_m;
  return c;
}
}  // namespace

TEST_CASE("a parabola has loading exponent 2 and its one drop is the largest jump", "[findings]") {
  const double a = 35e3 / std::pow(7e-3, 2.0);  // 35 kN at 7 mm
  const ugm::CompressionOutcome smooth = power_curve(a, 2.0, 35e3, 0.0);
  CHECK(ugm::loading_curve_exponent(smooth) == Approx(2.0).epsilon(1e-9));
  CHECK(ugm::largest_load_drop_kN(smooth) == Approx(0.0).margin(1e-12));
  const ugm::CompressionOutcome linear = power_curve(35e3 / 7e-3, 1.0, 35e3, 0.0);
  CHECK(ugm::loading_curve_exponent(linear) == Approx(1.0).epsilon(1e-9));
  CHECK(ugm::initial_secant_stiffness(linear, 5e3) == Approx(5e6).epsilon(1e-9));
  CHECK(ugm::upper_secant_stiffness(linear, 5e3) == Approx(5e6).epsilon(1e-6));

  // The record after the drop sits 4 kN below the parabola; the fall from the record before is 4 kN
  // less the parabola's own rise over one step.
  const ugm::CompressionOutcome jumpy = power_curve(a, 2.0, 35e3, 4e3);
  const auto at = std::find_if(jumpy.curve.begin(), jumpy.curve.end(), [](const ugm::CurvePoint& p) { return p.fractured == 1; });
  REQUIRE(at != jumpy.curve.begin());
  const double rise_N = a * std::pow(at->compression_m, 2.0) - (at - 1)->force_N;
  CHECK(ugm::largest_load_drop_kN(jumpy) == Approx((4e3 - rise_N) / 1e3).epsilon(1e-9));
}

TEST_CASE("the breakage history of a run ends at its Bg and its size classes are its sieve analysis", "[findings][slow]") {
  const fs::path dir = ugm::test::scratch("findings_history");
  const ugm::Experiment mini = ugm::load_experiment((fixtures / "mini_crush").string());
  ugm::RunOptions options;
  options.cache_dir = dir / "cache";
  options.strength_seed = 3;
  // Weaker than Table 3, so that the 100 spheres break several times over (a history to check)
  // whatever packing the preparation of the day makes.
  ugm::ModelParameters weaker;
  weaker.set("sigma_w_MPa", 200.0);
  const ugm::RunResult run = ugm::simulate(mini, weaker, options);
  REQUIRE(run.n_fractured > 2);

  const ugm::Packing packing = ugm::packing_of_run(mini, run, options.cache_dir);
  const auto history = ugm::breakage_history(mini, run, packing);
  REQUIRE(history.size() >= 2);
  CHECK(history.back().bg_percent == Approx(run.bg_percent).margin(1e-9));
  CHECK(history.front().bg_percent == 0.0);
  // With one size class Bg is the fractured volume share, so it never falls. (With several classes
  // Marsal's Bg can: a class that gained fragments and then breaks in turn loses its gain.)
  for (std::size_t k = 1; k < history.size(); ++k) {
    CHECK(history[k].force_kN > history[k - 1].force_kN);
    CHECK(history[k].bg_percent >= history[k - 1].bg_percent);
  }
  CHECK(history.back().force_kN <= run.compression.peak_force_N / 1e3 + 1e-9);
  CHECK(ugm::bg_at_load(history, 0.0) == 0.0);
  CHECK(ugm::bg_at_load(history, 1e9) == history.back().bg_percent);

  const ugm::FractureDistribution d = ugm::fracture_distribution(mini, {run}, {packing});
  CHECK(d.fractured == run.n_fractured);
  CHECK(std::accumulate(d.height_share_percent.begin(), d.height_share_percent.end(), 0.0) == Approx(100.0));
  CHECK(std::accumulate(d.fractured_volume_share_percent.begin(), d.fractured_volume_share_percent.end(), 0.0) == Approx(100.0));
  REQUIRE(d.specimen_volume_share_percent.size() == run.retained_before_percent.size());
  for (std::size_t c = 0; c < d.specimen_volume_share_percent.size(); ++c)
    CHECK(d.specimen_volume_share_percent[c] == Approx(run.retained_before_percent[c]).margin(1e-9));
  CHECK(ugm::inertial_number_at_first_fracture(run) > 0.0);
}

TEST_CASE("E moves the initial stiffness and sigma_w moves Bg (one-at-a-time elasticities)", "[findings][slow]") {
  const fs::path dir = ugm::test::scratch("findings_sensitivity");
  const ugm::Experiment mini = ugm::load_experiment((fixtures / "mini_crush").string());
  ugm::FitSpec seeds;
  seeds.seeds = 4;
  seeds.run.cache_dir = dir / "cache";
  const ugm::SensitivityStudy s =
      ugm::parameter_sensitivity(dir / "runs.sqlite", mini, ugm::ModelParameters{}, {"E_GPa", "sigma_w_MPa"}, 0.2, 2.0, seeds);
  REQUIRE(s.parameters.size() == 2);
  CHECK(s.simulated == 16);
  const auto& e = s.parameters[0];
  const auto& sw = s.parameters[1];
  INFO("E: initial " << e.initial_stiffness.value << " +- " << e.initial_stiffness.stderr_ << ", Bg " << e.bg.value);
  INFO("sigma_w: initial " << sw.initial_stiffness.value << " +- " << sw.initial_stiffness.stderr_ << ", Bg " << sw.bg.value << " +- "
                           << sw.bg.stderr_);
  // A stiffer material is stiffer, more than a stronger one is; a stronger one breaks less.
  CHECK(e.initial_stiffness.value > 2.0 * e.initial_stiffness.stderr_);
  CHECK(std::abs(e.initial_stiffness.value) > std::abs(sw.initial_stiffness.value));
  CHECK(sw.bg.value < -2.0 * sw.bg.stderr_);
}

TEST_CASE("a finding about fitted parameters holds only when each was measured and holds", "[findings]") {
  using P = ugm::ParameterAgainstPaper;
  const P e_holds{"E_GPa", 45.0, std::pair{30.0, 60.0}}, s_holds{"sigma_w_MPa", 300.0, std::pair{200.0, 400.0}};
  CHECK(ugm::paper_values_verdict({e_holds, s_holds}).rfind("yes", 0) == 0);
  // Cw without an interval: not shown, never "yes" (the reproduction row 1 of build 3cb30b8 said yes).
  const std::string unmeasured = ugm::paper_values_verdict({e_holds, s_holds, P{"cw", 0.3, std::nullopt}});
  CHECK(unmeasured.rfind("not shown", 0) == 0);
  CHECK(unmeasured.find("cw not identifiable") != std::string::npos);
  // An interval that excludes the value says no, naming it, whatever else is missing.
  const std::string excluded = ugm::paper_values_verdict({P{"E_GPa", 45.0, std::pair{50.0, 60.0}}, s_holds, P{"cw", 0.3, std::nullopt}});
  CHECK(excluded.rfind("no (the interval of E_GPa", 0) == 0);
}
