#pragma once
// The model a simulation runs: a variant per role and the values of their parameters, by the names
// the registry's parameter table declares (core/model_registry.hpp). Values not set are the table's
// defaults (the paper's Table 3, or a variant's own parameter at its base-model value).

#include <string>
#include <vector>

#include "core/fragment_model.hpp"
#include "core/instrument.hpp"
#include "core/parameter_declaration.hpp"
#include "core/parameter_set.hpp"
#include "core/weakening.hpp"
#include "core/weibull_failure.hpp"

namespace ugm {

enum class ModelRole;

class ModelParameters {
 public:
  std::string failure = WeibullFailure::registry_name;
  std::string weakening = StiffnessReduction::registry_name;
  std::string fragments = NextSmallerSieveFragments::registry_name;
  std::string instrument = AsRecorded::registry_name;  // a model of the test: never simulated, never in a simulation key
  // false: no contact ever fails (the paper's stage 1 fits E with breakage switched off). Written to
  // JSON only when false, so the keys and files of ordinary runs are what they were before it existed.
  bool breakage = true;

  // The value set, or the table's default. Throws std::invalid_argument naming the parameter and
  // the known ones when nothing in the table declares it.
  double value(const std::string& name) const;
  // Accepts any parameter the table declares (or its alias); validate() checks that the chosen
  // variants read it.
  void set(const std::string& name, double value);
  // The chosen variants' parameters (the contact law's included), in key order.
  std::vector<ParameterDeclaration> declarations() const;
  // Every one of those, resolved; and those one role's variant reads.
  ParameterSet values() const;
  ParameterSet values_of(ModelRole role) const;  // those the variant chosen for `role` reads

  // Throws std::invalid_argument naming the parameter, its value and the range expected, an unknown
  // variant, or a parameter set that the chosen variants do not read.
  void validate() const;
  // The same model with each variant whose own parameters are all at their defaults (it is then
  // the base model) named as its role's base variant: equal models get equal simulation keys.
  ModelParameters canonical() const;
  // What a simulation depends on: canonical(), the instrument as recorded (it acts on the measured
  // record only).
  ModelParameters for_simulation() const;
  // The variant chosen for a role.
  const std::string& variant_of(ModelRole role) const;
  std::string& variant_of(ModelRole role);
  // The values given (by name); the rest are defaults. JSON: io/model_parameters_json.hpp.
  const ParameterSet& given() const { return set_; }

 private:
  ParameterSet set_;  // only the values given; the rest are defaults
};

}  // namespace ugm
