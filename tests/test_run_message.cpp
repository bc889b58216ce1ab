// A run as a message between MPI ranks (io/run_message.hpp): what arrives is what was sent, to the
// bit, and a message that would simulate another test than its key names is refused.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "io/run_message.hpp"
#include "test_paths.hpp"

namespace {

using ugm::test::fixtures;
using ugm::test::scratch;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("a run result sent as a message arrives bit-identical, NaN included", "[mpi][message]") {
  const auto dir = scratch("run_message");
  const ugm::Experiment mini = ugm::load_experiment((fixtures / "mini_crush").string());
  ugm::RunOptions o;
  o.cache_dir = dir / "cache";
  o.strength_seed = 3;
  const ugm::RunResult sent = ugm::simulate(mini, ugm::ModelParameters{}, o);
  REQUIRE(sent.fractures.size() > 0);  // the fracture records travel too
  ugm::RunResult with_nan = sent;
  with_nan.porosity_at_preload = NAN;  // a field older records leave NaN; JSON text would lose it

  const ugm::RunResult got = ugm::run_result_from_json(ugm::from_message(ugm::to_message(ugm::run_result_json(sent))));
  CHECK(got.experiment_id == sent.experiment_id);
  CHECK(ugm::parameters_json(got.parameters) == ugm::parameters_json(sent.parameters));
  CHECK(got.options.strength_seed == 3);
  CHECK(got.options.cache_dir == o.cache_dir);
  CHECK(same_bits(got.bg_percent, sent.bg_percent));
  CHECK(same_bits(got.porosity, sent.porosity));
  CHECK(same_bits(got.compression.peak_force_N, sent.compression.peak_force_N));
  CHECK(same_bits(got.compression.time_step_s, sent.compression.time_step_s));
  CHECK(got.compression.steps == sent.compression.steps);
  REQUIRE(got.compression.curve.size() == sent.compression.curve.size());
  for (std::size_t k = 0; k < sent.compression.curve.size(); ++k) {
    CHECK(same_bits(got.compression.curve[k].compression_m, sent.compression.curve[k].compression_m));
    CHECK(same_bits(got.compression.curve[k].force_N, sent.compression.curve[k].force_N));
    CHECK(got.compression.curve[k].fractured == sent.compression.curve[k].fractured);
    CHECK(got.compression.curve[k].unloading == sent.compression.curve[k].unloading);
  }
  REQUIRE(got.fractures.size() == sent.fractures.size());
  for (std::size_t k = 0; k < sent.fractures.size(); ++k) {
    CHECK(got.fractures[k].particle == sent.fractures[k].particle);
    CHECK(got.fractures[k].contact == sent.fractures[k].contact);
    CHECK(same_bits(got.fractures[k].normal_force_N, sent.fractures[k].normal_force_N));
  }
  CHECK(got.retained_after_percent == sent.retained_after_percent);
  // Written to a record, the received run is the sent one (the database's own summary of it).
  CHECK(got.summary_json() == sent.summary_json());
  const ugm::RunResult nan_got = ugm::run_result_from_json(ugm::from_message(ugm::to_message(ugm::run_result_json(with_nan))));
  CHECK(std::isnan(nan_got.porosity_at_preload));
}

TEST_CASE("a simulation request decodes to the same test, and a tampered one is refused", "[mpi][message]") {
  const ugm::Experiment graded = ugm::load_experiment((fixtures / "mini_graded").string());
  ugm::ModelParameters p;
  p.set("E_GPa", 42.0);
  ugm::RunOptions o;
  o.packing_seed = 5;
  o.speed_mm_per_s = 3.0;
  o.target_inertial_number = 3e-4;
  const nlohmann::json j = ugm::from_message(ugm::to_message(ugm::simulation_request_json(graded, p, o)));
  const ugm::SimulationRequest r = ugm::simulation_request_from_json(j);
  CHECK(r.simulation_key == ugm::simulation_key(graded, p, o));
  CHECK(ugm::simulation_key(r.experiment, r.parameters, r.options) == ugm::simulation_key(graded, p, o));
  CHECK(r.options.speed_mm_per_s == 3.0);
  CHECK(r.options.target_inertial_number == 3e-4);
  CHECK(r.experiment.repetitions.empty());  // the test definition travels, not the measurements

  nlohmann::json moved = j;
  moved["experiment"]["pmax_kN"] = graded.pmax_kN * 2.0;
  CHECK_THROWS_WITH(ugm::simulation_request_from_json(moved), Catch::Contains("simulation key") && Catch::Contains("not the sender's"));
  nlohmann::json cut = j;
  cut["options"].erase("strength_seed");
  CHECK_THROWS_WITH(ugm::simulation_request_from_json(cut), Catch::Contains("strength_seed") && Catch::Contains("missing"));
  CHECK_THROWS_WITH(ugm::from_message({0xff, 0x00, 0x13}), Catch::Contains("not valid CBOR"));
}
