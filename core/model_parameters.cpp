#include "core/model_parameters.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/model_registry.hpp"
#include "core/number_text.hpp"

namespace ugm {

namespace {

const ParameterDeclaration& declaration_of(const std::string& name) {
  const ModelRegistry& registry = builtin_model_registry();
  const ParameterDeclaration* d = registry.find_parameter(name);
  if (!d) throw std::invalid_argument("unknown parameter '" + name + "'; expected one of " + registry.parameter_names_text());
  return *d;
}

}  // namespace

double ModelParameters::value(const std::string& name) const {
  const ParameterDeclaration& d = declaration_of(name);
  const auto found = set_.find(d.name);
  return found == set_.end() ? d.default_value : found->second;
}

void ModelParameters::set(const std::string& name, double value) { set_[declaration_of(name).name] = value; }

const std::string& ModelParameters::variant_of(ModelRole role) const { return const_cast<ModelParameters*>(this)->variant_of(role); }

std::string& ModelParameters::variant_of(ModelRole role) {
  switch (role) {
    case ModelRole::failure: return failure;
    case ModelRole::weakening: return weakening;
    case ModelRole::fragments: return fragments;
    case ModelRole::instrument: return instrument;
  }
  throw std::logic_error("ModelParameters: unknown role");
}

std::vector<ParameterDeclaration> ModelParameters::declarations() const {
  std::vector<std::string> chosen;
  for (ModelRole role : all_model_roles) chosen.push_back(variant_of(role));
  return builtin_model_registry().parameters_of(chosen);
}

ParameterSet ModelParameters::values() const {
  ParameterSet out;
  for (const auto& d : declarations()) out[d.name] = value(d.name);
  return out;
}

ParameterSet ModelParameters::values_of(ModelRole role) const {
  ParameterSet out;
  for (const auto& d : builtin_model_registry().variant(role, variant_of(role)).parameters) out[d.name] = value(d.name);
  return out;
}

void ModelParameters::validate() const {
  const ModelRegistry& registry = builtin_model_registry();
  const std::vector<ParameterDeclaration> chosen = declarations();  // unknown variants fail here
  for (const auto& [name, value] : set_) {
    if (std::none_of(chosen.begin(), chosen.end(), [&](const ParameterDeclaration& d) { return d.name == name; }))
      throw std::invalid_argument("parameter " + name + " = " + number_text(value) + " belongs to " + registry.declared_by(name) +
                                  "; the model chosen (failure " + failure + ", weakening " + weakening + ", fragments " + fragments +
                                  ", instrument " + instrument + ") does not read it");
  }
  for (const auto& d : chosen) d.check(value(d.name));
}

ModelParameters ModelParameters::canonical() const {
  const ModelRegistry& registry = builtin_model_registry();
  ModelParameters c = *this;
  for (ModelRole role : all_model_roles) {
    std::string& chosen = c.variant_of(role);
    const std::string& base = registry.base_variant(role);
    if (chosen == base) continue;
    const VariantInfo& variant = registry.variant(role, chosen);
    const VariantInfo& base_info = registry.variant(role, base);
    bool at_base = true;
    std::vector<std::string> own;
    for (const auto& d : variant.parameters) {
      const bool shared = std::any_of(base_info.parameters.begin(), base_info.parameters.end(),
                                      [&](const ParameterDeclaration& b) { return b.name == d.name; });
      if (shared) continue;
      own.push_back(d.name);
      if (value(d.name) != d.default_value) at_base = false;
    }
    if (!at_base) continue;
    chosen = base;
    for (const auto& name : own) c.set_.erase(name);
  }
  return c;
}

ModelParameters ModelParameters::for_simulation() const {
  ModelParameters s = canonical();
  const ModelRegistry& registry = builtin_model_registry();
  for (const auto& d : registry.variant(ModelRole::instrument, s.instrument).parameters) s.set_.erase(d.name);
  s.instrument = registry.base_variant(ModelRole::instrument);
  return s;
}

}  // namespace ugm
