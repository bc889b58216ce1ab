#include "calib/fit_file.hpp"

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/number_text.hpp"
#include "io/model_parameters_json.hpp"
#include "io/simulation.hpp"

namespace ugm {

ModelParameters parameters_from_fit_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(file.string() + ": cannot be read (expected a fit result file)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(file.string() + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.contains("parameters") || !j["parameters"].is_object())
    throw std::invalid_argument(file.string() + ": field 'parameters' missing; expected a fit result file");
  nlohmann::json flat = nlohmann::json::object();
  for (const auto& [key, value] : j["parameters"].items()) {
    if (value.is_object()) {
      if (!value.contains("value")) throw std::invalid_argument(file.string() + ": field 'parameters." + key + ".value' missing");
      flat[key] = value["value"];
    } else {
      flat[key] = value;
    }
  }
  ModelParameters p;
  try {
    p = parameters_from_json(flat, file.string() + ": field 'parameters'");
    p.validate();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    throw std::invalid_argument((what.rfind(file.string(), 0) == 0 ? what : file.string() + ": " + what) +
                                " (a parameter file from another model?)");
  }
  return p;
}


ParameterUncertainty parameter_uncertainty_from_fit_file(const std::filesystem::path& file) {
  parameters_from_fit_file(file);  // refuses a file of another model first
  std::ifstream in(file);
  const nlohmann::json j = nlohmann::json::parse(in);
  ParameterUncertainty u;
  for (const auto& [name, p] : j["parameters"].items()) {
    if (!p.is_object() || !p.value("fitted", false)) continue;
    if (p.contains("stderr") && p["stderr"].is_number()) {
      u.names.push_back(name);
      u.stderrs.push_back(p["stderr"].get<double>());
    } else {
      u.not_propagated.push_back(name);
    }
  }
  const auto n = static_cast<Eigen::Index>(u.names.size());
  u.covariance = Eigen::MatrixXd::Zero(n, n);
  std::vector<std::string> corr_names;
  if (j.contains("correlation") && j["correlation"].contains("names")) corr_names = j["correlation"]["names"].get<std::vector<std::string>>();
  for (Eigen::Index a = 0; a < n; ++a)
    for (Eigen::Index b = 0; b < n; ++b) {
      double rho = a == b ? 1.0 : 0.0;
      const auto ia = std::find(corr_names.begin(), corr_names.end(), u.names[static_cast<std::size_t>(a)]);
      const auto ib = std::find(corr_names.begin(), corr_names.end(), u.names[static_cast<std::size_t>(b)]);
      if (a != b && ia != corr_names.end() && ib != corr_names.end()) {
        const auto& cell = j["correlation"]["matrix"][static_cast<std::size_t>(ia - corr_names.begin())][static_cast<std::size_t>(ib - corr_names.begin())];
        if (cell.is_number()) rho = cell.get<double>();
      }
      u.covariance(a, b) = rho * u.stderrs[static_cast<std::size_t>(a)] * u.stderrs[static_cast<std::size_t>(b)];
    }
  return u;
}

double target_inertial_number_of_fit(const nlohmann::json& fit, const std::filesystem::path& file) {
  if (!fit.is_object() || !fit.contains("target_inertial_number")) return default_target_inertial_number;
  const nlohmann::json& t = fit["target_inertial_number"];
  if (!t.is_number() || !(t.get<double>() > 0.0) || t.get<double>() > max_target_inertial_number)
    throw std::invalid_argument(file.string() + ": field 'target_inertial_number': expected an inertial number in (0, " + number_text(max_target_inertial_number) +
                                "], got " + t.dump());
  return t.get<double>();
}

FitRecord fit_record_from_file(const std::filesystem::path& file) {
  FitRecord r;
  r.file = file;
  r.parameters = parameters_from_fit_file(file);
  r.uncertainty = parameter_uncertainty_from_fit_file(file);
  std::ifstream in(file);
  const nlohmann::json j = nlohmann::json::parse(in);
  auto field = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key)) throw std::invalid_argument(file.string() + ": field '" + key + "' missing; expected a fit result file");
    return j[key];
  };
  const nlohmann::json& fitted = field("fitted");
  if (!fitted.is_array() || fitted.empty())
    throw std::invalid_argument(file.string() + ": field 'fitted': expected a non-empty list of parameter names, got " + fitted.dump());
  for (const auto& name : fitted) {
    const auto declared = r.parameters.declarations();
    if (!name.is_string() || std::none_of(declared.begin(), declared.end(), [&](const ParameterDeclaration& d) { return d.name == name.get<std::string>(); }))
      throw std::invalid_argument(file.string() + ": field 'fitted': " + name.dump() + " is not a parameter of the fit's model");
    r.fitted.push_back(name.get<std::string>());
  }
  if (j.contains("experiments")) {
    const nlohmann::json& ids = j["experiments"];
    if (!ids.is_array() || ids.empty())
      throw std::invalid_argument(file.string() + ": field 'experiments': expected a list of experiment ids, got " + ids.dump());
    for (const auto& id : ids) {
      if (!id.is_string()) throw std::invalid_argument(file.string() + ": field 'experiments': expected ids, got " + id.dump());
      r.experiments.push_back(id.get<std::string>());
    }
  } else {
    const nlohmann::json& id = field("experiment");
    if (!id.is_string()) throw std::invalid_argument(file.string() + ": field 'experiment': expected an experiment id, got " + id.dump());
    r.experiments.push_back(id.get<std::string>());
  }
  r.objective = objective_spec_from_json(field("objective_definition"), file.string() + ": field 'objective_definition'");
  const nlohmann::json& seeds = field("seeds");
  if (!seeds.is_object() || !seeds.contains("count") || !seeds["count"].is_number_integer() || seeds["count"].get<int>() < 1)
    throw std::invalid_argument(file.string() + ": field 'seeds.count': expected a whole number >= 1, got " + seeds.dump());
  r.seeds = seeds["count"].get<int>();
  if (j.contains("preparation")) r.preparation = j["preparation"];
  r.target_inertial_number = target_inertial_number_of_fit(j, file);
  return r;
}

}  // namespace ugm
