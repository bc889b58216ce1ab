#pragma once
// Reading a fit result file (fit_*.json, README "fit result file"): its parameters as a model to
// simulate, and its fitted parameters' covariance for what validation and diagnosis propagate. A
// file from another model (variant or parameter set) is refused by name. `fit` writes the file.

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "calib/objective.hpp"

#include "core/loading_protocol.hpp"
#include "core/model_parameters.hpp"

namespace ugm {

// Reads a fit result file (or any file with a `parameters` object of the same form) into model
// parameters; refuses a file from another model (weakening or fragment variant, or parameter set).
ModelParameters parameters_from_fit_file(const std::filesystem::path& file);

// The fitted, identifiable parameters of a fit file with their covariance (from stderr and the
// correlation matrix). Parameters without an interval are listed in `not_propagated`.
struct ParameterUncertainty {
  std::vector<std::string> names;
  std::vector<double> stderrs;
  Eigen::MatrixXd covariance;
  std::vector<std::string> not_propagated;
};
ParameterUncertainty parameter_uncertainty_from_fit_file(const std::filesystem::path& file);

// A fit file's `target_inertial_number` (the default where it has none); throws naming the file
// and the field on a value that is no inertial number in (0, max_target_inertial_number], the
// range a run takes.
double target_inertial_number_of_fit(const nlohmann::json& fit, const std::filesystem::path& file);

// Everything a diagnosis takes from a fit file: the model at the fit, what was fitted and its
// covariance, the calibration set, the objective and the seeds it was fitted with.
struct FitRecord {
  std::filesystem::path file;
  ModelParameters parameters;
  ParameterUncertainty uncertainty;
  std::vector<std::string> fitted;
  std::vector<std::string> experiments;  // the calibration set's ids, as the fit named them
  ObjectiveSpec objective;
  int seeds = 0;
  nlohmann::json preparation;            // null for a fit from before issue 14
  // What its runs' head speed control aimed at (`target_inertial_number`, written where it was not
  // the default): a diagnosis or validation simulates the same way unless told otherwise.
  double target_inertial_number = default_target_inertial_number;
};
// Throws naming the file and field on anything missing or malformed.
FitRecord fit_record_from_file(const std::filesystem::path& file);

}  // namespace ugm
