#include "calib/synthetic_lab.hpp"

#include "core/model_registry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include "io/atomic_file.hpp"
#include "core/build_version.hpp"
#include "io/packing_store.hpp"
#include "core/physics_version.hpp"
#include "core/number_text.hpp"
#include "core/seeded_random.hpp"
#include "core/units.hpp"

namespace ugm {

namespace {

constexpr int synth_format_version = 1;
// The simulated curve is recorded this finely so the logger's samples interpolate real detail.
constexpr double simulated_record_every_mm = 0.01;

// x rounded to a resolution of the form 10^-k (or a whole number of units), dividing by the exact
// integer 1/resolution so that 1398.7 comes out as the double nearest to 1398.7.
double round_to(double x, double resolution) {
  if (resolution >= 1.0) return std::round(x / resolution) * resolution;
  const double per_unit = std::round(1.0 / resolution);
  return std::round(x * per_unit) / per_unit;
}

int decimals_of(double resolution) { return std::max(0, static_cast<int>(std::lround(-std::log10(resolution)))); }

struct LoadingBranchMm {
  std::vector<double> compression_mm, force_kN;
  double force_at(double u_mm) const {
    const auto it = std::lower_bound(compression_mm.begin(), compression_mm.end(), u_mm);
    if (it == compression_mm.begin()) return force_kN.front();
    if (it == compression_mm.end()) return force_kN.back();
    const std::size_t k = static_cast<std::size_t>(it - compression_mm.begin());
    const double t = (u_mm - compression_mm[k - 1]) / (compression_mm[k] - compression_mm[k - 1]);
    return force_kN[k - 1] + t * (force_kN[k] - force_kN[k - 1]);
  }
};

LoadingBranchMm loading_branch(const RunResult& result) {
  LoadingBranchMm c;
  for (const CurvePoint& p : result.compression.curve) {
    if (p.unloading) break;
    const double u = units::m_to_mm(p.compression_m);
    if (!c.compression_mm.empty() && u <= c.compression_mm.back()) continue;
    c.compression_mm.push_back(u);
    c.force_kN.push_back(units::N_to_kN(p.force_N));
  }
  return c;
}

// The logger: a row every random step of piston travel, raw piston position, noisy force.
// `instrument`: the error the record carries beyond the stated compliance (none for the base model).
std::string logger_csv(const LoadingBranchMm& curve, double compliance_mm_per_N, const Instrument& instrument, const LabModel& lab,
                       SeededRandom& rng) {
  std::string out = "displacement_mm,force_kN\n";
  const int u_decimals = decimals_of(lab.displacement_resolution_mm), f_decimals = decimals_of(lab.force_resolution_kN);
  const double u_end = curve.compression_mm.back();
  double last_piston = -1e300;
  char row[96];
  for (double u = 0.0;; u += lab.mean_sample_step_mm * (0.5 + rng.uniform_open())) {
    const bool last = u >= u_end;
    if (last) u = u_end;
    const double true_force_kN = curve.force_at(u);
    const double u_m = units::mm_to_m(u), force_N = units::kN_to_N(true_force_kN);
    const double instrument_error_mm = units::m_to_mm(instrument.recorded_m(u_m, force_N) - u_m);  // exactly 0 as recorded
    const double piston = round_to(u + instrument_error_mm + units::kN_to_N(true_force_kN) * compliance_mm_per_N, lab.displacement_resolution_mm);
    const double force = round_to(std::max(0.0, true_force_kN + rng.gaussian(lab.load_cell_noise_kN)), lab.force_resolution_kN);
    // The piston never moves back under displacement control; where the specimen springs back at a
    // load drop the logger waits until the piston passes its last written position.
    if (piston >= last_piston) {
      std::snprintf(row, sizeof row, "%.*f,%.*f\n", u_decimals, piston, f_decimals, force);
      out += row;
      last_piston = piston;
    }
    if (last) break;
  }
  return out;
}

nlohmann::ordered_json masses_g(const std::vector<double>& percent_pan_first, double mass_g, double keep_fraction, double resolution,
                                double& pan_g) {
  nlohmann::ordered_json on_sieves = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < percent_pan_first.size(); ++k) {
    const double g = round_to(percent_pan_first[k] / 100.0 * mass_g * keep_fraction, resolution);
    if (k == 0) pan_g = g;
    else on_sieves.push_back(g);
  }
  return on_sieves;
}

nlohmann::ordered_json read_ordered(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(file.string() + ": cannot be read");
  return nlohmann::ordered_json::parse(in);
}

std::string describe(const SynthSpec& spec) {
  const ModelParameters& p = spec.parameters;
  std::string model = (p.failure == builtin_model_registry().base_variant(ModelRole::failure) ? "" : "failure " + p.failure + ", ") +
                      "weakening " + p.weakening + ", fragments " + p.fragments;
  for (const ParameterDeclaration& d : p.declarations()) {
    char value[64];
    std::snprintf(value, sizeof value, "%g", p.value(d.name));
    model += ", " + d.symbol + " " + value + (d.unit.empty() ? "" : " " + d.unit);
  }
  char text[512];
  std::snprintf(text, sizeof text,
                "; %zu repetitions, each its own packing and strength seed; piston curve with machine compliance and load-cell noise %g kN; "
                "every input in provenance.generator (ugmcalib synth --regenerate FOLDER rebuilds it)",
                spec.packing_seeds.size(), spec.lab.load_cell_noise_kN);
  return "made by `ugmcalib synth` (the DEM simulator as a stand-in laboratory), not measured: " + model + text;
}

void replace_folder(const std::filesystem::path& staged, const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  if (!fs::exists(out)) {
    fs::rename(staged, out);
    return;
  }
  const fs::path old = out.parent_path() / ("." + out.filename().string() + ".old-" + std::to_string(getpid()));
  fs::rename(out, old);
  fs::rename(staged, out);
  fs::remove_all(old);
}

}  // namespace

nlohmann::ordered_json LabModel::to_json() const {
  return {{"noise_seed", noise_seed},
          {"load_cell_noise_kN", load_cell_noise_kN},
          {"mean_sample_step_mm", mean_sample_step_mm},
          {"displacement_resolution_mm", displacement_resolution_mm},
          {"force_resolution_kN", force_resolution_kN},
          {"balance_resolution_g", balance_resolution_g},
          {"sieving_loss_max_percent", sieving_loss_max_percent},
          {"mass_spread_g", mass_spread_g}};
}

LabModel LabModel::from_json(const nlohmann::json& j, const std::string& where) {
  LabModel lab;
  if (!j.is_object()) throw std::invalid_argument(where + ": value " + j.dump() + " is not an object");
  auto number = [&](const char* key, double& target) {
    if (!j.contains(key) || !j[key].is_number()) throw std::invalid_argument(where + "." + key + ": missing or not a number");
    target = j[key].get<double>();
  };
  if (!j.contains("noise_seed") || !j["noise_seed"].is_number_unsigned())
    throw std::invalid_argument(where + ".noise_seed: missing or not a non-negative integer");
  lab.noise_seed = j["noise_seed"].get<std::uint64_t>();
  number("load_cell_noise_kN", lab.load_cell_noise_kN);
  number("mean_sample_step_mm", lab.mean_sample_step_mm);
  number("displacement_resolution_mm", lab.displacement_resolution_mm);
  number("force_resolution_kN", lab.force_resolution_kN);
  number("balance_resolution_g", lab.balance_resolution_g);
  number("sieving_loss_max_percent", lab.sieving_loss_max_percent);
  number("mass_spread_g", lab.mass_spread_g);
  return lab;
}

SynthSpec default_synth_spec(int repetitions) {
  SynthSpec spec;
  for (int k = 1; k <= repetitions; ++k) {
    spec.packing_seeds.push_back(100 + static_cast<std::uint64_t>(k));
    spec.strength_seeds.push_back(200 + static_cast<std::uint64_t>(k));
  }
  return spec;
}

void synthesise(const Experiment& definition, const SynthSpec& spec, const std::filesystem::path& out,
                const SimulationHooks& hooks) {
  namespace fs = std::filesystem;
  spec.parameters.validate();
  if (spec.packing_seeds.empty() || spec.packing_seeds.size() != spec.strength_seeds.size())
    throw std::invalid_argument("synth: " + std::to_string(spec.packing_seeds.size()) + " packing seeds and " +
                                std::to_string(spec.strength_seeds.size()) + " strength seeds; expected one of each per repetition");
  const LabModel& lab = spec.lab;
  if (!(lab.load_cell_noise_kN >= 0 && lab.mean_sample_step_mm > 0 && lab.displacement_resolution_mm > 0 &&
        lab.force_resolution_kN > 0 && lab.balance_resolution_g > 0 && lab.sieving_loss_max_percent >= 0 &&
        lab.sieving_loss_max_percent < 1 && lab.mass_spread_g >= 0))
    throw std::invalid_argument("synth: laboratory model " + lab.to_json().dump() +
                                ": expected noise >= 0, steps and resolutions > 0, 0 <= sieving loss < 1 %, mass spread >= 0");

  nlohmann::ordered_json dataset = read_ordered(definition.definition_file);
  dataset.erase("repetitions");
  SeededRandom rng(lab.noise_seed);
  const auto instrument = builtin_model_registry().make_instrument(spec.parameters.instrument,
                                                                   spec.parameters.values_of(ModelRole::instrument));
  nlohmann::ordered_json repetitions = nlohmann::ordered_json::array();
  nlohmann::ordered_json generator_reps = nlohmann::ordered_json::array();
  std::vector<std::pair<std::string, std::string>> curve_files;

  for (std::size_t k = 0; k < spec.packing_seeds.size(); ++k) {
    const std::string id = "r" + std::to_string(k + 1);
    Experiment specimen = definition;
    specimen.repetitions.clear();
    specimen.mass_g = round_to(definition.mass_g + lab.mass_spread_g * (2.0 * rng.uniform_open() - 1.0), lab.balance_resolution_g);
    RunOptions run = spec.run;
    run.packing_seed = spec.packing_seeds[k];
    run.strength_seed = spec.strength_seeds[k];
    run.record_every_mm = simulated_record_every_mm;
    if (hooks.message)
      hooks.message("repetition " + id + " of " + std::to_string(spec.packing_seeds.size()) + ": packing seed " +
               std::to_string(run.packing_seed) + ", strength seed " + std::to_string(run.strength_seed) + ", " +
               number_text(specimen.mass_g) + " g");
    const RunResult result = simulate(specimen, spec.parameters, run, hooks);

    const LoadingBranchMm curve = loading_branch(result);
    if (curve.compression_mm.size() < 2) throw std::runtime_error("synth: repetition " + id + " recorded no loading curve");
    const std::string curve_name = id + "_curve.csv";
    curve_files.emplace_back(curve_name, logger_csv(curve, definition.machine_compliance_mm_per_N, *instrument, lab, rng));

    const double loss = lab.sieving_loss_max_percent / 100.0 * rng.uniform_open();
    double pan_before = 0.0, pan_after = 0.0;
    nlohmann::ordered_json before = masses_g(result.retained_before_percent, specimen.mass_g, 1.0, lab.balance_resolution_g, pan_before);
    nlohmann::ordered_json after = masses_g(result.retained_after_percent, specimen.mass_g, 1.0 - loss, lab.balance_resolution_g, pan_after);
    repetitions.push_back({{"id", id},
                           {"specimen_mass_g", specimen.mass_g},
                           {"initial_porosity", round_to(result.porosity, 0.001)},
                           {"curve", {{"file", curve_name}, {"displacement", "piston"}}},
                           {"sieve_before_g", before},
                           {"sieve_after_g", after},
                           {"pan_before_g", pan_before},
                           {"pan_after_g", pan_after},
                           {"bg_percent", nullptr}});
    generator_reps.push_back({{"id", id},
                              {"packing_seed", run.packing_seed},
                              {"strength_seed", run.strength_seed},
                              {"simulated",
                               {{"n_particles", result.n_particles},
                                {"porosity", result.porosity},
                                {"bg_percent", result.bg_percent},
                                {"n_fractured", result.n_fractured},
                                {"peak_force_kN", units::N_to_kN(result.compression.peak_force_N)},
                                {"compression_at_peak_mm", units::m_to_mm(result.compression.compression_at_peak_m)}}}});
  }

  nlohmann::ordered_json run_json = {{"time_step_safety", spec.run.time_step_safety},
                                     {"speed_mm_per_s", spec.run.speed_mm_per_s ? nlohmann::ordered_json(*spec.run.speed_mm_per_s)
                                                                                : nlohmann::ordered_json(nullptr)}};
  if (!spec.run.default_speed_control()) run_json["target_inertial_number"] = spec.run.target_inertial_number;
  if (!spec.run.preparation.is_legacy()) run_json["preparation"] = preparation_json(spec.run.preparation);
  dataset["provenance"] = {{"kind", "synthetic"},
                           {"source", describe(spec)},
                           {"generator",
                            {{"tool", "ugmcalib synth"},
                             {"format_version", synth_format_version},
                             {"code_version", build_version()},
                             // what the data depend on: a dataset made under another physics or
                             // packing generator does not regenerate bit for bit
                             {"physics_version", physics_version},
                             {"packing_version", generator_version_of(spec.run.preparation)},
                             {"parameters", parameters_json(spec.parameters)},
                             {"run", run_json},
                             {"lab", lab.to_json()},
                             {"repetitions", generator_reps}}}};
  dataset["repetitions"] = repetitions;

  // Stage the whole folder beside its destination, then swap it in.
  const fs::path target = fs::absolute(out).lexically_normal();
  fs::create_directories(target.parent_path());
  const fs::path staged = target.parent_path() / ("." + target.filename().string() + ".tmp-" + std::to_string(getpid()));
  fs::remove_all(staged);
  fs::create_directories(staged);
  try {
    for (const auto& [name, text] : curve_files) write_file_atomically(staged / name, text);
    write_file_atomically(staged / "experiment.json", dataset.dump(2) + "\n");
    replace_folder(staged, target);
  } catch (...) {
    fs::remove_all(staged);
    throw;
  }
}

SynthSpec synth_spec_from_provenance(const Experiment& dataset) {
  const std::string where = dataset.definition_file.string() + ": field 'provenance.generator";
  const nlohmann::json* provenance = dataset.raw.contains("provenance") ? &dataset.raw["provenance"] : nullptr;
  if (!provenance || !provenance->contains("generator") || !(*provenance)["generator"].is_object())
    throw std::invalid_argument(dataset.definition_file.string() +
                                ": field 'provenance.generator' missing; only datasets made by `ugmcalib synth` can be regenerated");
  const nlohmann::json& g = (*provenance)["generator"];
  if (!g.contains("format_version") || g["format_version"] != synth_format_version)
    throw std::invalid_argument(where + ".format_version': value " + (g.contains("format_version") ? g["format_version"].dump() : "missing") +
                                "; expected " + std::to_string(synth_format_version));
  SynthSpec spec;
  spec.parameters = parameters_from_json(g.value("parameters", nlohmann::json()), where + ".parameters'");
  spec.lab = LabModel::from_json(g.value("lab", nlohmann::json()), where + ".lab'");
  const nlohmann::json run = g.value("run", nlohmann::json::object());
  if (run.contains("time_step_safety")) spec.run.time_step_safety = run["time_step_safety"].get<double>();
  if (run.contains("speed_mm_per_s") && run["speed_mm_per_s"].is_number()) spec.run.speed_mm_per_s = run["speed_mm_per_s"].get<double>();
  if (run.contains("target_inertial_number")) spec.run.target_inertial_number = run["target_inertial_number"].get<double>();
  // Datasets made before the preparation was recorded were made by the single pour of packing-v2.
  spec.run.preparation = run.contains("preparation") ? preparation_from_json(run["preparation"], where + ".run.preparation'")
                                                     : PreparationSpec::legacy();
  const nlohmann::json reps = g.value("repetitions", nlohmann::json::array());
  for (std::size_t k = 0; k < reps.size(); ++k) {
    const std::string field = where + ".repetitions[" + std::to_string(k) + "]'";
    if (!reps[k].contains("packing_seed") || !reps[k]["packing_seed"].is_number_unsigned() || !reps[k].contains("strength_seed") ||
        !reps[k]["strength_seed"].is_number_unsigned())
      throw std::invalid_argument(field + ": expected packing_seed and strength_seed as non-negative integers");
    spec.packing_seeds.push_back(reps[k]["packing_seed"].get<std::uint64_t>());
    spec.strength_seeds.push_back(reps[k]["strength_seed"].get<std::uint64_t>());
  }
  if (spec.packing_seeds.empty()) throw std::invalid_argument(where + ".repetitions': empty; expected one entry per repetition");
  return spec;
}

}  // namespace ugm
