#pragma once
// The measures behind the paper's findings (MODEL.md §10), computed from recorded runs: the size of
// breakage jumps, the shape of the loading curve, Bg against the load reached, where fractured
// particles sit (height, size class), the inertial number at the onset of breakage, and which
// parameter moves which output (one-at-a-time elasticities). `ugmcalib report reproduction` puts
// them beside the paper's statements.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "calib/calibration.hpp"
#include "io/experiment.hpp"
#include "io/simulation.hpp"
#include "core/specimen.hpp"

namespace ugm {

// Largest drop of the force between consecutive loading records (a breakage "jump"), kN.
double largest_load_drop_kN(const CompressionOutcome& test);

// Exponent b of P = a u^b, least squares in log-log (gsl_fit_linear) over the loading records with
// P between lo and hi times the peak force: 2 is the paper's "roughly parabolic". NaN below 3 records.
double loading_curve_exponent(const CompressionOutcome& test, double lo_fraction = 0.1, double hi_fraction = 0.9);

// The inertial number at the onset of breakage: at the first loading record at or after the first
// fracture. NaN when nothing fractured.
double inertial_number_at_first_fracture(const RunResult& run);

// The run's packing (from the cache, deposited if missing): the particles' sizes and the specimen
// height behind the fracture positions. Same packing as the run by construction of its key.
Packing packing_of_run(const Experiment& experiment, const RunResult& run, const std::filesystem::path& cache_dir);

// Bg reached by each load during one test: the particles fractured while the force so far stayed
// at or below P, sieved with the run's fragment model. One point per load at which a particle
// fractured for the first time (fractures while unloading count at the peak force); starts at
// (0, 0). The last point is the run's own Bg.
struct BreakagePoint {
  double force_kN;
  double bg_percent;
};
std::vector<BreakagePoint> breakage_history(const Experiment& experiment, const RunResult& run, const Packing& packing);
// The history's Bg at load P (a step function).
double bg_at_load(const std::vector<BreakagePoint>& history, double force_kN);

// Where the fractured particles sit, pooled over runs: the share of fractured particles per tenth
// of the relative height z / (H - u) (H: top of the packing, u: compression at the fracture), and
// the share of the fractured volume per size class of the experiment's sieves (pan first), beside
// each class's share of the specimen volume.
struct FractureDistribution {
  std::size_t fractured = 0;
  std::vector<double> height_share_percent;             // 10 bins, bottom first
  double upper_half_percent = 0.0;
  std::vector<double> class_lower_mm;                   // per size class: its sieve, 0 for the pan
  std::vector<double> fractured_volume_share_percent;   // per size class
  std::vector<double> specimen_volume_share_percent;    // per size class, before the test
};
FractureDistribution fracture_distribution(const Experiment& experiment, const std::vector<RunResult>& runs,
                                           const std::vector<Packing>& packings);

// Whether fitted parameters hold the paper's values: a finding holds only when every parameter it
// names was measured (has an interval) and its interval holds the value. "yes (...)", "no (...)"
// naming the parameters whose interval excludes it, or "not shown (...)" naming those without one.
struct ParameterAgainstPaper {
  std::string name;
  double paper_value = 0.0;
  std::optional<std::pair<double, double>> ci95;  // none: not identifiable
};
std::string paper_values_verdict(const std::vector<ParameterAgainstPaper>& parameters);

// One-at-a-time sensitivity on K seeds with common random numbers: each parameter at (1 ± step)
// times its value; elasticity d ln(output) / d ln(parameter) of the mean output, with a standard
// error from the per-seed paired differences. Outputs: the secant stiffness to `initial_force_kN`
// (the "initial stiffness"), the secant stiffness from there to Pmax (the "curve above 5 kN") and Bg.
struct Elasticity {
  double value = 0.0, stderr_ = 0.0;
};
struct ParameterSensitivity {
  std::string parameter;
  double low = 0.0, high = 0.0;
  Elasticity initial_stiffness, upper_stiffness, bg;
};
struct SensitivityStudy {
  double initial_force_kN = 5.0;
  std::vector<ParameterSensitivity> parameters;
  int simulated = 0, reused = 0;
};
// The two secant stiffnesses of one run, N/m; NaN when the curve does not reach the force.
double initial_secant_stiffness(const CompressionOutcome& test, double force_N);
double upper_secant_stiffness(const CompressionOutcome& test, double from_force_N);
SensitivityStudy parameter_sensitivity(const RunPlace& database, const Experiment& experiment, const ModelParameters& parameters,
                                       const std::vector<std::string>& names, double relative_step, double initial_force_kN,
                                       const FitSpec& seeds_and_run);

}  // namespace ugm
