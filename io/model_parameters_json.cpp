#include "io/model_parameters_json.hpp"

#include <stdexcept>

#include "core/model_registry.hpp"

namespace ugm {

nlohmann::ordered_json parameters_json(const ModelParameters& p) {
  const ModelRegistry& registry = builtin_model_registry();
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& d : p.declarations()) {
    const double v = p.value(d.name);
    if (registry.is_base_parameter(d.name) || v != d.default_value) j[d.name] = v;
  }
  if (p.failure != registry.base_variant(ModelRole::failure)) j["failure"] = p.failure;
  if (p.instrument != registry.base_variant(ModelRole::instrument)) j["instrument"] = p.instrument;
  j["weakening"] = p.weakening;
  j["fragments"] = p.fragments;
  if (!p.breakage) j["breakage"] = false;
  return j;
}

ModelParameters parameters_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument(where + ": value " + j.dump() + " is not an object of model parameters");
  const ModelRegistry& registry = builtin_model_registry();
  ModelParameters p;
  const std::pair<const char*, std::string*> names[] = {
      {"failure", &p.failure}, {"weakening", &p.weakening}, {"fragments", &p.fragments}, {"instrument", &p.instrument}};
  for (const auto& [key, value] : j.items()) {
    bool known = false;
    if (const ParameterDeclaration* d = registry.find_parameter(key); d && d->name == key) {
      if (!value.is_number()) throw std::invalid_argument(where + "." + key + ": value " + value.dump() + " is not a number");
      p.set(key, value.get<double>()), known = true;
    }
    for (const auto& [name, target] : names)
      if (key == name) {
        if (!value.is_string()) throw std::invalid_argument(where + "." + key + ": value " + value.dump() + " is not a string");
        *target = value.get<std::string>(), known = true;
      }
    if (key == "breakage") {
      if (!value.is_boolean()) throw std::invalid_argument(where + ".breakage: value " + value.dump() + " is not true or false");
      p.breakage = value.get<bool>(), known = true;
    }
    if (!known)
      throw std::invalid_argument(where + ": unknown model parameter '" + key + "'; expected " + registry.parameter_names_text() +
                                  ", failure, weakening, fragments, instrument, breakage");
  }
  return p;
}

}  // namespace ugm
