#pragma once
// The files one simulated test leaves in its folder: curve.csv, fractures.csv, summary.json and the
// curve figure (curve.png with its CSV and gnuplot script).

#include <filesystem>
#include <string>

#include "io/simulation.hpp"

namespace ugm::apps {

std::string curve_csv(const RunResult& result);
std::string fractures_csv(const RunResult& result);
void write_run_outputs(const std::filesystem::path& folder, const RunResult& result);

}  // namespace ugm::apps
