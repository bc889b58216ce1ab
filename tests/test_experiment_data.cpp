// The data layer of DATA.md: a hand-written lab dataset loads unchanged (thousands of uneven rows,
// pan fractions, unknown fields), the compliance correction, Bg from sieve masses, and the band.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "calib/measured_band.hpp"
#include "calib/objective.hpp"
#include "io/experiment.hpp"

#include "tests/test_paths.hpp"

namespace fs = std::filesystem;

namespace {

using ugm::test::fixtures;

fs::path data_scratch(const std::string& name) { return ugm::test::scratch("data_" + name); }

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

}  // namespace

TEST_CASE("a hand-written lab dataset loads unchanged", "[data]") {
  const ugm::Experiment e = ugm::load_experiment((fixtures / "handmade_lab").string());
  REQUIRE(e.repetitions.size() == 2);
  CHECK(e.provenance_kind == "lab");
  CHECK(e.raw.contains("lab_notes"));  // unknown fields are kept
  const ugm::Repetition& r1 = e.repetitions[0];
  CHECK(r1.force_N.size() == 2104);
  CHECK(r1.raw["remark"] == "unknown field");
  // Bg by hand: everything started on 11.2 mm; after the test 62.0 g of 1450 g lie below it (the
  // pan's 1.5 g included), so Bg = 62.0 / 1450 = 4.2759 %.
  REQUIRE(r1.bg_percent.has_value());
  CHECK(*r1.bg_percent == Approx(100.0 * 62.0 / 1450.0).epsilon(1e-12));
  // Piston data: u = u_piston - P C_m; the fixture's piston is u + P C_m, so u comes back.
  for (std::size_t k = 0; k < r1.force_N.size(); k += 97) {
    const double u_mm = 1e3 * r1.compression_m[k];
    const double f_kN = 1e-3 * r1.force_N[k];
    // the fixture's curve: f = 1 + 0.62 u^2 + 2 u (u in mm, f in kN), written to 4 and 3 decimals
    // rounding: 0.0005 kN in force, 0.00005 mm in piston position times the slope
    CHECK(std::abs(1.0 + 0.62 * u_mm * u_mm + 2.0 * u_mm - f_kN) < 1e-3 + 1e-4 * (1.24 * u_mm + 2.0));
  }
  CHECK(r1.peak_force_N() >= 35e3);
  CHECK(r1.compression_at_peak_m() == r1.compression_m.back());
}

TEST_CASE("the compliance correction applies to piston curves only", "[data]") {
  const fs::path dir = data_scratch("compliance");
  const std::string csv = "displacement_mm,force_kN\n0.0,1.0\n1.0,11.0\n";
  write(dir / "a.csv", csv);
  for (const std::string kind : {"piston", "compression"}) {
    write(dir / "experiment.json",
          R"({"id": "c", "specimen": {"mass_g": 100}, "gradation": {"sieves_mm": [8, 16], "passing_percent": [0, 100]},
              "test": {"pmax_kN": 11, "machine_compliance_mm_per_N": 1e-5},
              "repetitions": [{"id": "r1", "curve": {"file": "a.csv", "displacement": ")" + kind + R"("}, "bg_percent": 2.5}]})");
    const ugm::Experiment e = ugm::load_experiment(dir.string());
    const ugm::Repetition& r = e.repetitions[0];
    const double expected_last_mm = kind == "piston" ? 1.0 - 11e3 * 1e-5 : 1.0;
    CHECK(1e3 * r.compression_m[1] == Approx(expected_last_mm).epsilon(1e-12));
    CHECK(*r.bg_percent == 2.5);  // given directly when there are no sieve masses
  }
}

TEST_CASE("the band of repetitions on a common grid", "[data]") {
  const fs::path dir = data_scratch("band");
  // Two straight lines, F = 10 u and F = 20 u (kN, mm), the second stopping at 1 mm.
  write(dir / "r1.csv", "displacement_mm,force_kN\n0,0\n2,20\n");
  write(dir / "r2.csv", "displacement_mm,force_kN\n0,0\n0.25,5\n1,20\n");
  write(dir / "experiment.json",
        R"({"id": "b", "specimen": {"mass_g": 100}, "gradation": {"sieves_mm": [8, 16], "passing_percent": [0, 100]},
            "test": {"pmax_kN": 20}, "sieves_mm": [4, 8, 16],
            "repetitions": [{"id": "r1", "curve": {"file": "r1.csv"}, "sieve_before_g": [0, 100, 0], "sieve_after_g": [3, 97, 0]},
                            {"id": "r2", "curve": {"file": "r2.csv"}, "sieve_before_g": [0, 100, 0], "sieve_after_g": [5, 95, 0]}]})");
  const ugm::Experiment e = ugm::load_experiment(dir.string());
  const ugm::MeasuredBand band = ugm::measured_band(e, 0.5e-3);
  REQUIRE(band.points.size() == 5);  // 0, 0.5, 1, 1.5, 2 mm
  const ugm::BandPoint& half = band.points[1];
  CHECK(half.count == 2);
  CHECK(half.mean_force_N == Approx(7.5e3));
  CHECK(half.min_force_N == Approx(5e3));
  CHECK(half.max_force_N == Approx(10e3));
  CHECK(half.stddev_force_N == Approx(std::sqrt(2.0) * 2.5e3));  // sample standard deviation of {5, 10}
  CHECK(band.points[3].count == 1);
  CHECK(band.points[3].mean_force_N == Approx(15e3));
  CHECK(band.bg.count == 2);
  CHECK(band.bg.mean_percent == Approx(4.0));
  CHECK(band.bg.min_percent == Approx(3.0));
  CHECK(band.bg.max_percent == Approx(5.0));
}

TEST_CASE("a repetition needs both sieve arrays or neither", "[data]") {
  const fs::path dir = data_scratch("one_sieve_array");
  write(dir / "experiment.json",
        R"({"id": "s", "specimen": {"mass_g": 100}, "gradation": {"sieves_mm": [8, 16], "passing_percent": [0, 100]},
            "test": {"pmax_kN": 20}, "sieves_mm": [4, 8, 16],
            "repetitions": [{"id": "r1", "sieve_before_g": [0, 100, 0]}]})");
  CHECK_THROWS_WITH(ugm::load_experiment(dir.string()),
                    Catch::Contains("repetitions[0].sieve_after_g") && Catch::Contains("missing while the other sieve array is given"));
}

TEST_CASE("the repetitions' own scatter stays apart from the pooled and floored scale", "[data]") {
  // handmade_lab: two repetitions. Pooling with two made-up seed runs changes the scale the
  // residuals use, never what is reported as measured (build 3cb30b8 reported the pooled Bg sd as
  // measured in the fit file).
  const ugm::Experiment e = ugm::load_experiment((fixtures / "handmade_lab").string());
  ugm::ObjectiveSpec spec;
  ugm::MeasuredTargets t = ugm::measured_targets(e, spec, 2);
  std::vector<double> bg;
  for (const auto& r : e.repetitions) bg.push_back(*r.bg_percent);
  const double measured_sd = std::abs(bg[0] - bg[1]) / std::sqrt(2.0);
  CHECK(t.bg_measured_sd_percent == Approx(measured_sd).epsilon(1e-12));
  std::vector<ugm::RunResult> seeds(2);
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    seeds[k].bg_percent = 1.0 + 8.0 * double(k);  // a seed scatter far above the measured one
    for (int i = 0; i <= 100; ++i)
      seeds[k].compression.curve.push_back({1e-4 * i * (1.0 + 0.5 * double(k)), 400.0 * i, 0.0, 0.0, 0.0, 0, false});
  }
  const std::vector<double> measured_levels_sd = t.compression_measured_sd_m;
  ugm::pool_with_seed_scatter(t, spec, seeds);
  CHECK(t.bg_measured_sd_percent == Approx(measured_sd).epsilon(1e-12));
  CHECK(t.bg_sd_percent > 2.0 * measured_sd);
  CHECK(t.compression_measured_sd_m == measured_levels_sd);
  const nlohmann::ordered_json j = t.to_json();
  CHECK(j["bg_measured_sd_percent"].get<double>() == Approx(measured_sd).epsilon(1e-12));
  CHECK(j["bg_sd_used_percent"].get<double>() == Approx(t.bg_sd_percent));
  CHECK(j["levels"][0]["compression_measured_sd_mm"].get<double>() == Approx(1e3 * measured_levels_sd[0]));
  CHECK(j["levels"][0]["compression_sd_used_mm"].get<double>() == Approx(1e3 * t.compression_sd_m[0]));
}
