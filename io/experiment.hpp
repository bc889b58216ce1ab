#pragma once
// An experiment as ../shared/DATA.md defines it: the test to simulate (specimen, mould, gradation,
// loading) and, when measured, its repetitions. This is the one reader of experiment.json; the
// simulator, the calibration and the reports all take this type: nobody else parses these files.
// Loading checks every rule of DATA.md (see load_experiment) and applies the machine-compliance
// correction to piston curves, so a loaded repetition holds the specimen's own compression.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/number_distribution.hpp"  // max_dem_particles

namespace ugm {

struct DemRepresentation {
  enum class Kind { equal, gradation } kind = Kind::gradation;
  double diameter_mm = 0.0;               // for kind == equal
  std::optional<double> target_porosity;  // optional field of ours: porosity the DEM packing aims at
};

enum class DisplacementKind { piston, compression };

struct Repetition {
  std::string id;
  std::optional<double> specimen_mass_g;
  std::optional<double> initial_porosity;
  // The measured curve after the compliance correction u = u_piston - P C_m (DATA.md), from the
  // preload on; empty when the repetition has only a Bg.
  std::filesystem::path curve_file;
  DisplacementKind displacement_kind = DisplacementKind::compression;
  std::vector<double> compression_m;
  std::vector<double> force_N;
  // Sieve masses in grams, in the order of Experiment::sieves_mm (empty when only bg_percent is given).
  std::vector<double> sieve_before_g, sieve_after_g;
  double pan_before_g = 0.0, pan_after_g = 0.0;
  std::optional<double> bg_percent;       // from the sieve masses (eq. 19), else the given bg_percent
  nlohmann::json raw;                     // every field as given (unknown ones are kept, not used)

  bool has_curve() const { return !force_N.empty(); }
  double peak_force_N() const;
  double compression_at_peak_m() const;   // where the force is largest, after the compliance correction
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
  // What loaded but looks wrong (a machine compliance far above any real machine's): for the
  // command line to print, each line naming the file, field and value.
  std::vector<std::string> warnings;

  // The porosity the DEM specimen is prepared to: specimen.dem.target_porosity, else the mean of the
  // repetitions' initial_porosity, else the paper's DEM values (0.49 equal spheres, 0.44 graded).
  double target_porosity() const;
  bool has_measurements() const { return !repetitions.empty(); }
};

// Bounds of ours beyond DATA.md (experiments/README.md lists them): magnitudes outside them are a
// unit or typing error, refused by name at load time rather than simulated.
inline constexpr double min_specimen_porosity = 0.3;        // no random packing of aggregate is denser
inline constexpr double min_density_kg_m3 = 100.0, max_density_kg_m3 = 25000.0;  // foam glass to osmium
inline constexpr double max_mould_size_mm = 2000.0;
inline constexpr double max_sieve_mm = 1000.0;
inline constexpr double max_test_force_kN = 1e4;            // 10 MN
inline constexpr double max_rate_mm_per_s = 1e3;
inline constexpr double compliance_warning_mm_per_N = 1e-4; // 3.5 mm at 35 kN; the paper's machine: 8.22e-6

// The folder of an experiment: `id_or_path` itself when it is a folder, else `root`/`id_or_path`;
// the error lists the known experiments under root.
std::filesystem::path find_experiment_folder(const std::string& id_or_path, const std::filesystem::path& root);

// Reads `experiment.json` from a folder, or `experiments/<id>/experiment.json` under `root` when
// `id_or_path` names no folder, with the repetitions' curve files. Errors name the file, the JSON
// field or CSV line, the value and what was expected (std::invalid_argument). Beyond the types and
// ranges of each field it checks: passing percentages do not decrease; sieve mass arrays have one
// entry per sieve and sum (with the pan) to the repetition's specimen mass within 1 %; the
// displacement kind is "piston" or "compression"; curve files stay inside the experiment's folder.
// Also: the id is a safe file stem (io/safe_file_stem.hpp); every number within the bounds
// above; the mass fits the mould at min_specimen_porosity; the DEM has at most max_dem_particles;
// the gradation is a valid sieve table whatever the DEM representation; the head fits the mould;
// repetition ids and curve files are not repeated; only regular files are opened.
Experiment load_experiment(const std::string& id_or_path, const std::filesystem::path& root = "experiments");

}  // namespace ugm
