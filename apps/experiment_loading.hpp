#pragma once
// The command line's way to load an experiment: the one loader, with what loaded but looks wrong
// printed on stderr (the loader itself writes nothing).

#include <filesystem>
#include <string>

#include "io/experiment.hpp"

namespace ugm::apps {

Experiment load_experiment_and_warn(const std::string& id_or_path, const std::filesystem::path& root = "experiments");

}  // namespace ugm::apps
