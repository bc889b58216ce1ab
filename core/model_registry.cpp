#include "core/model_registry.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/units.hpp"
#include "core/weibull_failure.hpp"

namespace ugm {

namespace {

template <class Entries>
const auto& find_entry(const Entries& entries, const std::string& role, const std::string& name) {
  const auto found = std::find_if(entries.begin(), entries.end(),
                                  [&](const auto& entry) { return entry.info.name == name; });
  if (found == entries.end()) {
    std::string known;
    for (const auto& entry : entries) known += (known.empty() ? "" : ", ") + entry.info.name;
    throw std::invalid_argument("unknown " + role + " model '" + name + "'; known: " + known);
  }
  return *found;
}

template <class Entries>
void require_new_name(const Entries& entries, const std::string& role, const std::string& name) {
  for (const auto& entry : entries)
    if (entry.info.name == name)
      throw std::logic_error("ModelRegistry: " + role + " model '" + name + "' registered twice");
}

template <class Entries>
std::vector<VariantInfo> infos(const Entries& entries) {
  std::vector<VariantInfo> out;
  for (const auto& entry : entries) out.push_back(entry.info);
  return out;
}

}  // namespace

void ModelRegistry::add_weakening(VariantInfo info, WeakeningFactory factory) {
  require_new_name(weakenings_, "weakening", info.name);
  weakenings_.push_back({std::move(info), std::move(factory)});
}

void ModelRegistry::add_fragment_model(VariantInfo info, FragmentFactory factory) {
  require_new_name(fragment_models_, "fragment", info.name);
  fragment_models_.push_back({std::move(info), std::move(factory)});
}

void ModelRegistry::add_failure_law(VariantInfo info, FailureFactory factory) {
  require_new_name(failure_laws_, "failure", info.name);
  failure_laws_.push_back({std::move(info), std::move(factory)});
}

std::vector<VariantInfo> ModelRegistry::weakenings() const { return infos(weakenings_); }
std::vector<VariantInfo> ModelRegistry::fragment_models() const { return infos(fragment_models_); }
std::vector<VariantInfo> ModelRegistry::failure_laws() const { return infos(failure_laws_); }

std::unique_ptr<Weakening> ModelRegistry::make_weakening(const std::string& name,
                                                         const ParameterSet& parameters) const {
  return find_entry(weakenings_, "weakening", name).factory(parameters);
}

std::unique_ptr<FragmentModel> ModelRegistry::make_fragment_model(const std::string& name,
                                                                  const ParameterSet& parameters) const {
  return find_entry(fragment_models_, "fragment", name).factory(parameters);
}

std::unique_ptr<FailureLaw> ModelRegistry::make_failure_law(const std::string& name, const ParameterSet& parameters) const {
  return find_entry(failure_laws_, "failure", name).factory(parameters);
}

ModelRegistry builtin_model_registry() {
  // Table 3 of the paper
  constexpr double paper_cw = 0.3, paper_sigma_w_MPa = 300.0, paper_m = 3.87;
  ModelRegistry registry;
  registry.add_failure_law(
      {WeibullFailure::registry_name,
       "a particle fails at a contact when F >= sigma_F R0^2, sigma_F its Weibull strength at R0 (MODEL.md §5, eqs. 15-16)",
       {{"sigma_w_MPa", paper_sigma_w_MPa}, {"m", paper_m}}},
      [](const ParameterSet& given) -> std::unique_ptr<FailureLaw> {
        const ParameterReader read(WeibullFailure::registry_name, given, {"sigma_w_MPa", "m"});
        return std::make_unique<WeibullFailure>(
            WeibullParameters{units::MPa_to_Pa(read.get("sigma_w_MPa", paper_sigma_w_MPa)), read.get("m", paper_m)});
      });
  registry.add_weakening(
      {StiffnessReduction::registry_name,
       "E <- cw * E_initial at the first fracture; at most one fracture per particle (MODEL.md §6)",
       {{"cw", paper_cw}}},
      [](const ParameterSet& given) -> std::unique_ptr<Weakening> {
        const ParameterReader read(StiffnessReduction::registry_name, given, {"cw"});
        return std::make_unique<StiffnessReduction>(read.get("cw", paper_cw));
      });
  registry.add_fragment_model(
      {NextSmallerSieveFragments::registry_name,
       "the whole volume of a fractured particle moves to the next smaller sieve (MODEL.md §9)",
       {}},
      [](const ParameterSet& given) -> std::unique_ptr<FragmentModel> {
        const ParameterReader read(NextSmallerSieveFragments::registry_name, given, {});
        return std::make_unique<NextSmallerSieveFragments>();
      });
  return registry;
}

}  // namespace ugm
