#pragma once
// Command-line options shared by every command that simulates: the model parameters (in the units
// of their names) and a progress printer for stderr.

#include <chrono>
#include <string>

#include "core/simulation.hpp"

namespace CLI {
class App;
}

namespace ugm::apps {

// --E-GPa, --sigma-w-MPa, --cw, --m, --mu, --mu-wall, --nu, --weakening, --fragments.
void add_model_parameter_options(CLI::App& command, ModelParameters& parameters);

// "[ 42.0%] state, 12 s, ETA 17 s" on one stderr line, rewritten in place.
CompressionProgress progress_printer(std::chrono::steady_clock::time_point start, std::string prefix = "");

}  // namespace ugm::apps
