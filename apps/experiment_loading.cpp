#include "apps/experiment_loading.hpp"

#include <iostream>

namespace ugm::apps {

Experiment load_experiment_and_warn(const std::string& id_or_path, const std::filesystem::path& root) {
  Experiment e = load_experiment(id_or_path, root);
  for (const std::string& warning : e.warnings) std::cerr << "ugmcalib: warning: " << warning << "\n";
  return e;
}

}  // namespace ugm::apps
