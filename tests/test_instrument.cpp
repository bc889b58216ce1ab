// The instrument role: a model of the test, applied to the measured record. It never enters a
// simulation or its key; synth plants it in the piston record and reading the record through it
// takes it off again.

#include <catch2/catch.hpp>

#include "calib/calibration.hpp"
#include "calib/instrument_reading.hpp"
#include "calib/synthetic_lab.hpp"
#include "core/model_registry.hpp"
#include "io/simulation.hpp"
#include "tests/test_paths.hpp"

TEST_CASE("a miscalibrated instrument records u + dC P + s and reads it back, and as recorded is the identity", "[instrument][variants]") {
  const ugm::MiscalibratedInstrument off(0.02, 0.5);  // mm/kN, mm
  CHECK(off.recorded_m(3e-3, 10e3) == Approx(3e-3 + 0.2e-3 + 0.5e-3));
  CHECK(off.corrected_m(off.recorded_m(3e-3, 10e3), 10e3) == Approx(3e-3));
  const ugm::AsRecorded base;
  CHECK(base.recorded_m(3e-3, 10e3) == 3e-3);
  CHECK(base.corrected_m(3e-3, 10e3) == 3e-3);
  const auto built = ugm::builtin_model_registry().make_instrument("miscalibrated", {{"seating_offset_mm", 0.5}});
  CHECK(built->parameters().at("compliance_error_mm_per_kN") == 0.0);
  CHECK(built->recorded_m(1e-3, 5e3) == Approx(1.5e-3));
}

TEST_CASE("the instrument never enters a simulation key, and its parameters are refused by --fit and need the variant", "[instrument][variants][parameters]") {
  const ugm::Experiment experiment = ugm::load_experiment((ugm::test::fixtures / "mini_equal").string());
  const ugm::RunOptions options;
  ugm::ModelParameters base, off;
  off.instrument = "miscalibrated";
  off.set("dC", 0.02);
  off.set("s", 0.5);
  CHECK_NOTHROW(off.validate());
  CHECK(ugm::simulation_key(experiment, off, options) == ugm::simulation_key(experiment, base, options));
  CHECK(parameters_json(off)["instrument"] == "miscalibrated");
  CHECK(parameters_json(off)["seating_offset_mm"] == 0.5);
  CHECK(parameters_json(base).dump().find("instrument") == std::string::npos);

  ugm::ModelParameters stray;
  stray.set("s", 0.5);
  CHECK_THROWS_WITH(stray.validate(), Catch::Contains("instrument miscalibrated"));

  ugm::FitSpec spec;
  spec.start = off;
  spec.fit = {"seating_offset_mm"};
  CHECK_THROWS_WITH(spec.validate(), Catch::Contains("acts on the measured record"));
}

TEST_CASE("synth plants an instrument error in the record, and reading through the instrument takes it off", "[instrument][variants][synth]") {
  const std::filesystem::path dir = ugm::test::scratch("instrument");
  const ugm::Experiment definition = ugm::load_experiment((ugm::test::fixtures / "mini_equal").string());
  ugm::SynthSpec spec = ugm::default_synth_spec(1);
  spec.run.cache_dir = dir / "cache";
  ugm::synthesise(definition, spec, dir / "base");
  ugm::SynthSpec planted = spec;
  planted.parameters.instrument = "miscalibrated";
  planted.parameters.set("compliance_error_mm_per_kN", 0.05);
  planted.parameters.set("seating_offset_mm", 0.4);
  ugm::synthesise(definition, planted, dir / "planted");

  const ugm::Experiment base = ugm::load_experiment((dir / "base").string());
  const ugm::Experiment recorded = ugm::load_experiment((dir / "planted").string());
  const double peak_kN = base.repetitions.at(0).peak_force_N() / 1e3;
  const double shift_mm = 1e3 * (recorded.repetitions.at(0).compression_at_peak_m() - base.repetitions.at(0).compression_at_peak_m());
  INFO("peak " << peak_kN << " kN, the record's compression at it moved by " << shift_mm << " mm");
  CHECK(shift_mm == Approx(0.05 * peak_kN + 0.4).margin(0.02));  // the logger's resolution and noise
  const ugm::Experiment read = ugm::as_read_by(recorded, planted.parameters);
  CHECK(1e3 * read.repetitions.at(0).compression_at_peak_m() == Approx(1e3 * base.repetitions.at(0).compression_at_peak_m()).margin(0.02));
  CHECK(ugm::as_read_by(base, spec.parameters).repetitions.at(0).compression_m == base.repetitions.at(0).compression_m);
}
