#pragma once
// An experiment as ../shared/DATA.md defines it: the test to simulate (specimen, mould, gradation,
// loading) and, when measured, its repetitions. This is the one reader of experiment.json; the
// simulator, the calibration and the reports all take this type. (The data issue extends it with
// the curves, the compliance correction and the checks of every DATA.md rule.)

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ugm {

struct DemRepresentation {
  enum class Kind { equal, gradation } kind = Kind::gradation;
  double diameter_mm = 0.0;               // for kind == equal
  std::optional<double> target_porosity;  // optional field of ours: porosity the DEM packing aims at
};

struct Repetition {
  std::string id;
  std::optional<double> specimen_mass_g;
  std::optional<double> initial_porosity;
  nlohmann::json raw;                     // every field as given, for the data layer
};

struct Experiment {
  std::filesystem::path folder;
  std::filesystem::path definition_file;
  std::string id;
  std::string description;
  std::string provenance_kind;
  double density_kg_m3 = 2650.0;
  double mass_g = 0.0;
  DemRepresentation dem;
  double mould_inner_diameter_mm = 100.0;
  double mould_height_mm = 205.0;
  double head_diameter_mm = 99.72;
  std::vector<double> gradation_sieves_mm;
  std::vector<double> gradation_passing_percent;
  double preload_kN = 1.0;
  double pmax_kN = 0.0;
  double rate_mm_per_s = 1.0;
  double machine_compliance_mm_per_N = 8.22e-6;
  std::vector<double> sieves_mm;          // for Bg
  std::vector<Repetition> repetitions;
  nlohmann::json raw;

  // The porosity the DEM specimen is prepared to: specimen.dem.target_porosity, else the mean of the
  // repetitions' initial_porosity, else the paper's DEM values (0.49 equal spheres, 0.44 graded).
  double target_porosity() const;
};

// Reads `experiment.json` from a folder, or `experiments/<id>/experiment.json` under `root` when
// `id_or_path` names no folder. Errors name the file, the JSON field, the value and what was
// expected (std::invalid_argument).
Experiment load_experiment(const std::string& id_or_path, const std::filesystem::path& root = "experiments");

}  // namespace ugm
