#pragma once
// One table that names the model variants and owns the parameter table: the contact law's
// material parameters and, per role (contact failure, weakening, fragments), each variant with the
// parameters it reads. The calibration, the diagnosis, the run database and the command line list
// and build them from here; adding a variant touches its own file and its line in
// builtin_model_registry().

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/failure_law.hpp"
#include "core/fragment_model.hpp"
#include "core/instrument.hpp"
#include "core/parameter_declaration.hpp"
#include "core/parameter_set.hpp"
#include "core/weakening.hpp"

namespace ugm {

enum class ModelRole { failure, weakening, fragments, instrument };
inline constexpr ModelRole all_model_roles[] = {ModelRole::failure, ModelRole::weakening, ModelRole::fragments, ModelRole::instrument};
const char* role_name(ModelRole role);  // "failure", "weakening", "fragments", "instrument"

struct VariantInfo {
  std::string name;
  std::string description;
  // Every parameter the variant reads, its role's shared ones (the base variant's) included. A
  // parameter of its own has the value at which the variant is the base model as its default.
  std::vector<ParameterDeclaration> parameters;
};

class ModelRegistry {
 public:
  using WeakeningFactory = std::function<std::unique_ptr<Weakening>(const ParameterSet&)>;
  using FragmentFactory = std::function<std::unique_ptr<FragmentModel>(const ParameterSet&)>;
  using FailureFactory = std::function<std::unique_ptr<FailureLaw>(const ParameterSet&)>;
  using InstrumentFactory = std::function<std::unique_ptr<Instrument>(const ParameterSet&)>;

  // The contact law's parameters (elasticity, friction), whatever the variants.
  void set_material_parameters(std::vector<ParameterDeclaration> parameters);
  // The order the simulation key writes the base model's parameters in; the others follow in the
  // order they were declared.
  void set_key_order(std::vector<std::string> base_parameter_names);
  // The first variant added to a role is its base model. A factory gets every parameter of its
  // variant, checked against its declaration, defaults filled in.
  void add_weakening(VariantInfo info, WeakeningFactory factory);
  void add_fragment_model(VariantInfo info, FragmentFactory factory);
  void add_failure_law(VariantInfo info, FailureFactory factory);
  void add_instrument(VariantInfo info, InstrumentFactory factory);

  std::vector<VariantInfo> weakenings() const;
  std::vector<VariantInfo> fragment_models() const;
  std::vector<VariantInfo> failure_laws() const;
  std::vector<VariantInfo> instruments() const;
  std::vector<VariantInfo> variants(ModelRole role) const;
  // Throws std::invalid_argument naming the role, the unknown variant and the known ones.
  const VariantInfo& variant(ModelRole role, const std::string& name) const;
  const std::string& base_variant(ModelRole role) const;

  const std::vector<ParameterDeclaration>& material_parameters() const { return material_; }
  // The material's and the chosen variants' parameters (one variant per role, in the order of
  // all_model_roles), each once, in key order.
  std::vector<ParameterDeclaration> parameters_of(const std::vector<std::string>& variant_per_role) const;
  // Every parameter that the material or any variant declares, each once, in key order.
  std::vector<ParameterDeclaration> all_parameters() const;
  // By name or alias; nullptr when nothing declares it.
  const ParameterDeclaration* find_parameter(const std::string& name_or_alias) const;
  // Declared by the material or a base variant: the base model's, always in the simulation key.
  bool is_base_parameter(const std::string& name) const;
  // "weakening size-dependent, weakening repeated": who declares it, for messages.
  std::string declared_by(const std::string& name) const;
  // "E_GPa, sigma_w_MPa, ...": every name, for messages.
  std::string parameter_names_text() const;

  // Throw std::invalid_argument naming the unknown variant and the known ones, a parameter the
  // variant does not declare and the ones it does, or a value outside its physical range.
  std::unique_ptr<Weakening> make_weakening(const std::string& name, const ParameterSet& parameters) const;
  std::unique_ptr<FragmentModel> make_fragment_model(const std::string& name, const ParameterSet& parameters) const;
  std::unique_ptr<FailureLaw> make_failure_law(const std::string& name, const ParameterSet& parameters) const;
  std::unique_ptr<Instrument> make_instrument(const std::string& name, const ParameterSet& parameters) const;

 private:
  template <class Factory>
  struct Entry {
    VariantInfo info;
    Factory factory;
  };
  void declare(const std::vector<ParameterDeclaration>& parameters);
  std::vector<Entry<WeakeningFactory>> weakenings_;
  std::vector<Entry<FragmentFactory>> fragment_models_;
  std::vector<Entry<FailureFactory>> failure_laws_;
  std::vector<Entry<InstrumentFactory>> instruments_;
  std::vector<ParameterDeclaration> material_;
  std::vector<std::string> key_order_;
  std::vector<ParameterDeclaration> declared_;  // every parameter once, in the order first declared
};

// Every variant's parameters, resolved: the given value or the declared default, each checked.
ParameterSet resolve_parameters(const VariantInfo& variant, const ParameterSet& given);

// The variants this build offers; the base model comes first in each role. Built once, never changed.
const ModelRegistry& builtin_model_registry();

}  // namespace ugm
