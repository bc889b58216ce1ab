// The stand-in laboratory: what `synth` writes loads back with the simulation's Bg (to the
// balance's rounding) and its curve (to the planted noise), and regenerates bit for bit.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "calib/measured_band.hpp"
#include "calib/synthetic_lab.hpp"
#include "core/physics_version.hpp"

#include "tests/test_paths.hpp"

namespace fs = std::filesystem;

namespace {

using ugm::test::fixtures;
const fs::path shipped = fs::path(UGM_TEST_SOURCE_DIR) / ".." / "experiments";

fs::path synth_scratch(const std::string& name) { return ugm::test::scratch("synth_" + name, false); }

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// experiment.json as JSON, without the one field that names the build that wrote it.
nlohmann::json without_code_version(const fs::path& file) {
  nlohmann::json j = nlohmann::json::parse(slurp(file));
  j["provenance"]["generator"].erase("code_version");
  return j;
}

ugm::SynthSpec mini_spec(const fs::path& cache) {
  ugm::SynthSpec spec = ugm::default_synth_spec(2);
  spec.run.cache_dir = cache;
  return spec;
}

}  // namespace

TEST_CASE("a synthetic dataset loads back with the simulated Bg and curve", "[synth]") {
  const fs::path cache = synth_scratch("cache_roundtrip"), out = synth_scratch("roundtrip");
  const ugm::Experiment definition = ugm::load_experiment((fixtures / "mini_equal").string());
  const ugm::SynthSpec spec = mini_spec(cache);
  ugm::synthesise(definition, spec, out);
  const ugm::Experiment data = ugm::load_experiment(out.string());
  REQUIRE(data.provenance_kind == "synthetic");
  REQUIRE(data.repetitions.size() == 2);
  for (std::size_t k = 0; k < data.repetitions.size(); ++k) {
    const ugm::Repetition& rep = data.repetitions[k];
    // The simulation behind this repetition, run again independently of synth's own record.
    ugm::Experiment specimen = definition;
    specimen.mass_g = *rep.specimen_mass_g;
    ugm::RunOptions run = spec.run;
    run.packing_seed = spec.packing_seeds[k];
    run.strength_seed = spec.strength_seeds[k];
    run.record_every_mm = 0.01;
    const ugm::RunResult truth = ugm::simulate(specimen, spec.parameters, run);
    CHECK(data.raw["provenance"]["generator"]["repetitions"][k]["simulated"]["bg_percent"].get<double>() == truth.bg_percent);

    // Bg to the balance's rounding: each of the 12 classes is off by at most half a resolution.
    const double rounding_bound = 100.0 * 12 * spec.lab.balance_resolution_g / *rep.specimen_mass_g;
    REQUIRE(rep.bg_percent.has_value());
    CHECK(std::abs(*rep.bg_percent - truth.bg_percent) <= rounding_bound);
    CHECK(truth.bg_percent > 0.0);

    // The compliance-corrected curve against the simulated one: residuals are the load-cell noise.
    std::vector<double> u_sim, f_sim;
    for (const auto& p : truth.compression.curve)
      if (!p.unloading && (u_sim.empty() || p.compression_m > u_sim.back())) u_sim.push_back(p.compression_m), f_sim.push_back(p.force_N);
    double sum_sq = 0.0;
    std::size_t n = 0, beyond_4_sigma = 0;
    const double sigma_N = 1e3 * spec.lab.load_cell_noise_kN;
    for (std::size_t s = 0; s < rep.force_N.size(); ++s) {
      const double u = rep.compression_m[s];
      const auto it = std::lower_bound(u_sim.begin(), u_sim.end(), u);
      if (it == u_sim.begin() || it == u_sim.end()) continue;
      const std::size_t j = static_cast<std::size_t>(it - u_sim.begin());
      const double f = f_sim[j - 1] + (u - u_sim[j - 1]) / (u_sim[j] - u_sim[j - 1]) * (f_sim[j] - f_sim[j - 1]);
      const double r = rep.force_N[s] - f;
      sum_sq += r * r, ++n;
      if (std::abs(r) > 4 * sigma_N) ++beyond_4_sigma;
    }
    REQUIRE(n > 100);
    const double rms = std::sqrt(sum_sq / n);
    CHECK(rms > 0.7 * sigma_N);  // the noise is really there
    CHECK(rms < 1.5 * sigma_N);  // and nothing but the noise
    CHECK(beyond_4_sigma <= n / 50);  // the odd sample at a load drop, where the slope is huge
    CHECK(rep.peak_force_N() > 0.99 * 1e3 * definition.pmax_kN);
  }
}

TEST_CASE("a synthetic dataset regenerates bit for bit from its own provenance", "[synth]") {
  const fs::path cache = synth_scratch("cache_regenerate"), first = synth_scratch("first"), second = synth_scratch("second");
  ugm::SynthSpec spec = mini_spec(cache);
  spec.parameters.set("sigma_w_MPa", 250.0);
  spec.lab.noise_seed = 7;
  ugm::synthesise(ugm::load_experiment((fixtures / "mini_equal").string()), spec, first);
  const ugm::Experiment made = ugm::load_experiment(first.string());
  const ugm::SynthSpec recovered = ugm::synth_spec_from_provenance(made);
  CHECK(recovered.parameters.value("sigma_w_MPa") == 250.0);
  CHECK(recovered.lab.noise_seed == 7);
  CHECK(recovered.packing_seeds == spec.packing_seeds);
  // The provenance names the physics and the packing generator the data were made under.
  CHECK(made.raw["provenance"]["generator"]["physics_version"] == ugm::physics_version);
  CHECK(made.raw["provenance"]["generator"]["packing_version"] == ugm::generator_version_of(spec.run.preparation));
  CHECK(recovered.run.preparation.layers == spec.run.preparation.layers);
  CHECK(recovered.run.preparation.levelling_plate_N == spec.run.preparation.levelling_plate_N);
  CHECK(recovered.run.preparation.levelling_plate_kPa == spec.run.preparation.levelling_plate_kPa);
  ugm::SynthSpec again = recovered;
  again.run.cache_dir = synth_scratch("cache_regenerate_fresh");  // from scratch: the packings too
  ugm::synthesise(made, again, second);
  for (const char* file : {"r1_curve.csv", "r2_curve.csv"}) CHECK(slurp(first / file) == slurp(second / file));
  CHECK(without_code_version(first / "experiment.json") == without_code_version(second / "experiment.json"));
}

TEST_CASE("the shipped single_20kN dataset regenerates exactly from its provenance", "[synth][shipped]") {
  const ugm::Experiment data = ugm::load_experiment((shipped / "single_20kN").string());
  REQUIRE(data.provenance_kind == "synthetic");
  ugm::SynthSpec spec = ugm::synth_spec_from_provenance(data);
  spec.run.cache_dir = synth_scratch("cache_shipped");
  const fs::path out = synth_scratch("shipped_single_20kN");
  ugm::synthesise(data, spec, out);
  for (const auto& rep : data.repetitions)
    CHECK(slurp(out / rep.curve_file.filename()) == slurp(rep.curve_file));
  CHECK(without_code_version(out / "experiment.json") == without_code_version(data.definition_file));
}

TEST_CASE("every shipped synthetic dataset records the physics and the preparation it was made under", "[synth][shipped]") {
  for (const char* id : {"single_35kN", "single_20kN", "dense_35kN", "dense_50kN"}) {
    const ugm::Experiment data = ugm::load_experiment((shipped / id).string());
    INFO(id);
    CHECK(data.raw["provenance"]["generator"]["physics_version"] == ugm::physics_version);
  }
  // ... and with today's default preparation (issue 14: packing-v4, the stiffening in sub-stages).
  for (const char* id : {"single_35kN", "single_20kN", "dense_35kN", "dense_50kN"}) {
    const ugm::Experiment data = ugm::load_experiment((shipped / id).string());
    INFO(id);
    CHECK(data.raw["provenance"]["generator"]["packing_version"] == ugm::generator_version_of(ugm::RunOptions{}.preparation));
  }
}

TEST_CASE("regeneration refuses a dataset that synth did not make", "[synth]") {
  const ugm::Experiment lab = ugm::load_experiment((fixtures / "handmade_lab").string());
  CHECK_THROWS_WITH(ugm::synth_spec_from_provenance(lab), Catch::Contains("provenance.generator") && Catch::Contains("synth"));
}
