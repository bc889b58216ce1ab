#pragma once
// One table that names the model variants, so the calibration, the diagnosis and the command line
// can list and build them by name. Adding a variant touches only model_registry.cpp.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/failure_law.hpp"
#include "core/fragment_model.hpp"
#include "core/parameter_set.hpp"
#include "core/weakening.hpp"

namespace ugm {

struct VariantInfo {
  std::string name;
  std::string description;
  ParameterSet default_parameters;
};

class ModelRegistry {
 public:
  using WeakeningFactory = std::function<std::unique_ptr<Weakening>(const ParameterSet&)>;
  using FragmentFactory = std::function<std::unique_ptr<FragmentModel>(const ParameterSet&)>;
  using FailureFactory = std::function<std::unique_ptr<FailureLaw>(const ParameterSet&)>;

  void add_weakening(VariantInfo info, WeakeningFactory factory);
  void add_fragment_model(VariantInfo info, FragmentFactory factory);
  void add_failure_law(VariantInfo info, FailureFactory factory);

  std::vector<VariantInfo> weakenings() const;
  std::vector<VariantInfo> fragment_models() const;
  std::vector<VariantInfo> failure_laws() const;

  // Throw std::invalid_argument naming the unknown variant and the known ones.
  std::unique_ptr<Weakening> make_weakening(const std::string& name, const ParameterSet& parameters) const;
  std::unique_ptr<FragmentModel> make_fragment_model(const std::string& name,
                                                     const ParameterSet& parameters) const;
  std::unique_ptr<FailureLaw> make_failure_law(const std::string& name, const ParameterSet& parameters) const;

 private:
  template <class Factory>
  struct Entry {
    VariantInfo info;
    Factory factory;
  };
  std::vector<Entry<WeakeningFactory>> weakenings_;
  std::vector<Entry<FragmentFactory>> fragment_models_;
  std::vector<Entry<FailureFactory>> failure_laws_;
};

// The variants this build offers; the base model comes first in each role.
ModelRegistry builtin_model_registry();

}  // namespace ugm
