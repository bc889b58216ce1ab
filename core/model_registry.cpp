#include "core/model_registry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/number_text.hpp"
#include "core/repeated_weakening.hpp"
#include "core/size_dependent_weakening.hpp"
#include "core/size_exponent_failure.hpp"
#include "core/split_fragments.hpp"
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

bool same_declaration(const ParameterDeclaration& a, const ParameterDeclaration& b) {
  return a.name == b.name && a.unit == b.unit && a.default_value == b.default_value && a.physical.lower == b.physical.lower &&
         a.physical.upper == b.physical.upper && a.search_lower == b.search_lower && a.search_upper == b.search_upper;
}

constexpr double unbounded = HUGE_VAL;

}  // namespace

const char* role_name(ModelRole role) {
  switch (role) {
    case ModelRole::failure: return "failure";
    case ModelRole::weakening: return "weakening";
    case ModelRole::fragments: return "fragments";
    case ModelRole::instrument: return "instrument";
  }
  return "?";
}

ParameterSet resolve_parameters(const VariantInfo& variant, const ParameterSet& given) {
  for (const auto& [key, value] : given) {
    const bool declared = std::any_of(variant.parameters.begin(), variant.parameters.end(),
                                      [&](const ParameterDeclaration& d) { return d.name == key; });
    if (!declared) {
      std::string expected;
      for (const auto& d : variant.parameters) expected += (expected.empty() ? "" : ", ") + d.name;
      throw std::invalid_argument("model variant '" + variant.name + "': unknown parameter '" + key + "' (value " + number_text(value) +
                                  "); expected " + (expected.empty() ? std::string("no parameters") : expected));
    }
  }
  ParameterSet resolved;
  for (const auto& d : variant.parameters) {
    const auto found = given.find(d.name);
    const double value = found == given.end() ? d.default_value : found->second;
    d.check(value);
    resolved[d.name] = value;
  }
  return resolved;
}

void ModelRegistry::declare(const std::vector<ParameterDeclaration>& parameters) {
  for (const auto& p : parameters) {
    const auto known = std::find_if(declared_.begin(), declared_.end(), [&](const ParameterDeclaration& d) { return d.name == p.name; });
    if (known == declared_.end()) {
      if (!p.physical.contains(p.default_value) || !(p.search_lower < p.search_upper) || !p.physical.contains(p.search_lower) ||
          !p.physical.contains(p.search_upper))
        throw std::logic_error("ModelRegistry: parameter " + p.name + ": default or search bounds outside " + p.expected());
      declared_.push_back(p);
    } else if (!same_declaration(*known, p)) {
      throw std::logic_error("ModelRegistry: parameter " + p.name + " declared twice, differently");
    }
  }
}

void ModelRegistry::set_material_parameters(std::vector<ParameterDeclaration> parameters) {
  declare(parameters);
  material_ = std::move(parameters);
}

void ModelRegistry::set_key_order(std::vector<std::string> base_parameter_names) { key_order_ = std::move(base_parameter_names); }

void ModelRegistry::add_weakening(VariantInfo info, WeakeningFactory factory) {
  require_new_name(weakenings_, "weakening", info.name);
  declare(info.parameters);
  weakenings_.push_back({std::move(info), std::move(factory)});
}

void ModelRegistry::add_fragment_model(VariantInfo info, FragmentFactory factory) {
  require_new_name(fragment_models_, "fragment", info.name);
  declare(info.parameters);
  fragment_models_.push_back({std::move(info), std::move(factory)});
}

void ModelRegistry::add_failure_law(VariantInfo info, FailureFactory factory) {
  require_new_name(failure_laws_, "failure", info.name);
  declare(info.parameters);
  failure_laws_.push_back({std::move(info), std::move(factory)});
}

void ModelRegistry::add_instrument(VariantInfo info, InstrumentFactory factory) {
  require_new_name(instruments_, "instrument", info.name);
  declare(info.parameters);
  instruments_.push_back({std::move(info), std::move(factory)});
}

std::vector<VariantInfo> ModelRegistry::instruments() const { return infos(instruments_); }
std::vector<VariantInfo> ModelRegistry::weakenings() const { return infos(weakenings_); }
std::vector<VariantInfo> ModelRegistry::fragment_models() const { return infos(fragment_models_); }
std::vector<VariantInfo> ModelRegistry::failure_laws() const { return infos(failure_laws_); }

std::vector<VariantInfo> ModelRegistry::variants(ModelRole role) const {
  switch (role) {
    case ModelRole::failure: return failure_laws();
    case ModelRole::weakening: return weakenings();
    case ModelRole::fragments: return fragment_models();
    case ModelRole::instrument: return instruments();
  }
  return {};
}

const VariantInfo& ModelRegistry::variant(ModelRole role, const std::string& name) const {
  switch (role) {
    case ModelRole::failure: return find_entry(failure_laws_, "failure", name).info;
    case ModelRole::weakening: return find_entry(weakenings_, "weakening", name).info;
    case ModelRole::fragments: return find_entry(fragment_models_, "fragment", name).info;
    case ModelRole::instrument: return find_entry(instruments_, "instrument", name).info;
  }
  throw std::logic_error("ModelRegistry: unknown role");
}

const std::string& ModelRegistry::base_variant(ModelRole role) const {
  auto first = [&](const auto& entries) -> const std::string& {
    if (entries.empty()) throw std::logic_error(std::string("ModelRegistry: no ") + role_name(role) + " model registered");
    return entries.front().info.name;
  };
  switch (role) {
    case ModelRole::failure: return first(failure_laws_);
    case ModelRole::weakening: return first(weakenings_);
    case ModelRole::fragments: return first(fragment_models_);
    case ModelRole::instrument: return first(instruments_);
  }
  throw std::logic_error("ModelRegistry: unknown role");
}

namespace {
// Key order: the base model's in the order given, then the rest as first declared.
void sort_in_key_order(std::vector<ParameterDeclaration>& parameters, const std::vector<std::string>& key_order,
                       const std::vector<ParameterDeclaration>& declared) {
  auto rank = [&](const ParameterDeclaration& p) {
    const auto k = std::find(key_order.begin(), key_order.end(), p.name);
    if (k != key_order.end()) return static_cast<std::size_t>(k - key_order.begin());
    const auto d = std::find_if(declared.begin(), declared.end(), [&](const ParameterDeclaration& q) { return q.name == p.name; });
    return key_order.size() + static_cast<std::size_t>(d - declared.begin());
  };
  std::stable_sort(parameters.begin(), parameters.end(), [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
}

void add_once(std::vector<ParameterDeclaration>& to, const std::vector<ParameterDeclaration>& from) {
  for (const auto& p : from)
    if (std::none_of(to.begin(), to.end(), [&](const ParameterDeclaration& q) { return q.name == p.name; })) to.push_back(p);
}
}  // namespace

std::vector<ParameterDeclaration> ModelRegistry::parameters_of(const std::vector<std::string>& variant_per_role) const {
  if (variant_per_role.size() != std::size(all_model_roles)) throw std::logic_error("parameters_of: one variant per role expected");
  std::vector<ParameterDeclaration> out = material_;
  for (std::size_t r = 0; r < variant_per_role.size(); ++r) add_once(out, variant(all_model_roles[r], variant_per_role[r]).parameters);
  sort_in_key_order(out, key_order_, declared_);
  return out;
}

std::vector<ParameterDeclaration> ModelRegistry::all_parameters() const {
  std::vector<ParameterDeclaration> out = declared_;
  sort_in_key_order(out, key_order_, declared_);
  return out;
}

const ParameterDeclaration* ModelRegistry::find_parameter(const std::string& name_or_alias) const {
  for (const auto& p : declared_)
    if (p.name == name_or_alias) return &p;
  for (const auto& p : declared_)
    if (p.answers_to(name_or_alias)) return &p;
  return nullptr;
}

bool ModelRegistry::is_base_parameter(const std::string& name) const {
  auto declares = [&](const VariantInfo& v) {
    return std::any_of(v.parameters.begin(), v.parameters.end(), [&](const ParameterDeclaration& p) { return p.name == name; });
  };
  if (std::any_of(material_.begin(), material_.end(), [&](const ParameterDeclaration& p) { return p.name == name; })) return true;
  for (ModelRole role : all_model_roles)
    if (declares(variant(role, base_variant(role)))) return true;
  return false;
}

std::string ModelRegistry::declared_by(const std::string& name) const {
  std::string owners;
  auto add = [&](const std::string& owner) { owners += (owners.empty() ? "" : ", ") + owner; };
  for (const auto& p : material_)
    if (p.name == name) add("the contact law");
  for (ModelRole role : all_model_roles)
    for (const VariantInfo& v : variants(role))
      for (const auto& p : v.parameters)
        if (p.name == name) add(std::string(role_name(role)) + " " + v.name);
  return owners;
}

std::string ModelRegistry::parameter_names_text() const {
  std::string names;
  for (const auto& p : all_parameters()) names += (names.empty() ? "" : ", ") + p.name;
  return names;
}

std::unique_ptr<Weakening> ModelRegistry::make_weakening(const std::string& name, const ParameterSet& parameters) const {
  const auto& entry = find_entry(weakenings_, "weakening", name);
  return entry.factory(resolve_parameters(entry.info, parameters));
}

std::unique_ptr<FragmentModel> ModelRegistry::make_fragment_model(const std::string& name, const ParameterSet& parameters) const {
  const auto& entry = find_entry(fragment_models_, "fragment", name);
  return entry.factory(resolve_parameters(entry.info, parameters));
}

std::unique_ptr<FailureLaw> ModelRegistry::make_failure_law(const std::string& name, const ParameterSet& parameters) const {
  const auto& entry = find_entry(failure_laws_, "failure", name);
  return entry.factory(resolve_parameters(entry.info, parameters));
}

std::unique_ptr<Instrument> ModelRegistry::make_instrument(const std::string& name, const ParameterSet& parameters) const {
  const auto& entry = find_entry(instruments_, "instrument", name);
  return entry.factory(resolve_parameters(entry.info, parameters));
}

namespace {

ModelRegistry make_builtin_registry() {
  // Defaults: Table 3 of the paper. Search bounds: a fit's default box, wide enough for any
  // aggregate the paper's method is meant for.
  const PhysicalRange positive{0.0, unbounded, false, false}, non_negative{0.0, unbounded, true, false};
  const ParameterDeclaration E{"E_GPa", "E", {"E"}, "GPa", 45.0, positive, 5.0, 150.0, "particle Young's modulus", true};
  const ParameterDeclaration mu{"mu", "mu", {}, "", 0.7, non_negative, 0.0, 1.2, "particle-particle friction coefficient"};
  const ParameterDeclaration mu_wall{"mu_wall", "mu_wall", {}, "", 0.7, non_negative, 0.0, 1.2, "particle-wall friction coefficient"};
  const ParameterDeclaration nu{"nu", "nu", {}, "", 0.15, {0.0, 0.5, true, false}, 0.0, 0.45, "particle Poisson ratio"};
  const ParameterDeclaration sigma_w{"sigma_w_MPa", "sigma_w", {"sigma_w", "sigmaw"}, "MPa", 300.0, positive, 50.0, 1000.0,
                                     "Weibull stress: the characteristic strength of a particle of the reference size", true};
  const ParameterDeclaration m{"m", "m", {}, "", 3.87, positive, 1.0, 10.0, "Weibull modulus: the spread of particle strengths"};
  const ParameterDeclaration cw{"cw", "Cw", {"Cw"}, "", 0.3, {0.0, 1.0, false, true}, 0.02, 1.0,
                                "stiffness after fracture as a share of the initial: E <- cw E_initial", true};

  ModelRegistry registry;
  registry.set_material_parameters({E, mu, mu_wall, nu});
  // The order the simulation key has always written the base model's parameters in: changing it
  // would orphan every recorded run.
  registry.set_key_order({E.name, sigma_w.name, cw.name, m.name, mu.name, mu_wall.name, nu.name});
  registry.add_failure_law(
      {WeibullFailure::registry_name,
       "a particle fails at a contact when F >= sigma_F R0^2, sigma_F its Weibull strength at R0 (MODEL.md §5, eqs. 15-16)",
       {sigma_w, m}},
      [](const ParameterSet& p) -> std::unique_ptr<FailureLaw> {
        return std::make_unique<WeibullFailure>(WeibullParameters{units::MPa_to_Pa(p.at("sigma_w_MPa")), p.at("m")});
      });
  registry.add_failure_law(
      {SizeExponentFailure::registry_name, "Weibull's law with the loaded volume scaling as R0^alpha instead of R0^3 (sigma_F ~ R0^(-alpha/m))",
       {sigma_w, m, {"alpha", "alpha", {}, "", 3.0, {0.0, 9.0, false, true}, 0.5, 6.0, "exponent of the loaded volume in Weibull's size effect (3: the base model)"}}},
      [](const ParameterSet& p) -> std::unique_ptr<FailureLaw> {
        return std::make_unique<SizeExponentFailure>(WeibullParameters{units::MPa_to_Pa(p.at("sigma_w_MPa")), p.at("m")}, p.at("alpha"));
      });
  registry.add_weakening({StiffnessReduction::registry_name,
                          "E <- cw * E_initial at the first fracture; at most one fracture per particle (MODEL.md §6)",
                          {cw}},
                         [](const ParameterSet& p) -> std::unique_ptr<Weakening> { return std::make_unique<StiffnessReduction>(p.at("cw")); });
  registry.add_weakening(
      {SizeDependentWeakening::registry_name, "Cw(d) = cw (d / 13 mm)^beta, at most 1: the softening after fracture depends on the size",
       {cw, {"beta", "beta", {}, "", 0.0, {-4.0, 4.0, true, true}, -3.0, 3.0, "exponent of Cw's size dependence (0: the base model)"}}},
      [](const ParameterSet& p) -> std::unique_ptr<Weakening> { return std::make_unique<SizeDependentWeakening>(p.at("cw"), p.at("beta")); });
  registry.add_weakening(
      {RepeatedWeakening::registry_name,
       "a fractured particle may fracture again, up to max_fractures times: E <- cw E and one sieve down each time, a fresh strength "
       "for a fragment of 1/sqrt(2) its size",
       {cw, {"max_fractures", "n", {"n"}, "", 1.0, {1.0, 10.0, true, true}, 1.0, 5.0,
             "most fractures per particle, a whole number (1: the base model)"}}},
      [](const ParameterSet& p) -> std::unique_ptr<Weakening> { return std::make_unique<RepeatedWeakening>(p.at("cw"), p.at("max_fractures")); });
  registry.add_fragment_model(
      {NextSmallerSieveFragments::registry_name, "the whole volume of a fractured particle moves to the next smaller sieve (MODEL.md §9)", {}},
      [](const ParameterSet&) -> std::unique_ptr<FragmentModel> { return std::make_unique<NextSmallerSieveFragments>(); });
  registry.add_fragment_model(
      {SplitFragments::registry_name, "a share of a fractured particle's volume to the next smaller sieve, the rest halving per sieve below",
       {{"next_sieve_share", "f", {"f"}, "", 1.0, {0.0, 1.0, true, true}, 0.0, 1.0,
         "share of a fractured particle's volume on the next smaller sieve (1: the base model)"}}},
      [](const ParameterSet& p) -> std::unique_ptr<FragmentModel> { return std::make_unique<SplitFragments>(p.at("next_sieve_share")); });
  // The instrument: a model of the test, applied to the measured record, never simulated.
  registry.add_instrument({AsRecorded::registry_name, "the record is the specimen's compression once the stated machine compliance is off", {}},
                          [](const ParameterSet&) -> std::unique_ptr<Instrument> { return std::make_unique<AsRecorded>(); });
  const PhysicalRange any_finite{-HUGE_VAL, HUGE_VAL, false, false};
  registry.add_instrument(
      {MiscalibratedInstrument::registry_name, "the stated machine compliance off by dC and the record's zero by a seating offset s",
       {{"compliance_error_mm_per_kN", "dC", {"dC"}, "mm/kN", 0.0, any_finite, -0.1, 0.1,
         "error of the stated machine compliance: the record reads dC P more (0: the base model)"},
        {"seating_offset_mm", "s", {"s"}, "mm", 0.0, any_finite, -2.0, 2.0, "offset of the record's zero: it reads s more (0: the base model)"}}},
      [](const ParameterSet& p) -> std::unique_ptr<Instrument> {
        return std::make_unique<MiscalibratedInstrument>(p.at("compliance_error_mm_per_kN"), p.at("seating_offset_mm"));
      });
  return registry;
}

}  // namespace

const ModelRegistry& builtin_model_registry() {
  static const ModelRegistry registry = make_builtin_registry();
  return registry;
}

}  // namespace ugm
