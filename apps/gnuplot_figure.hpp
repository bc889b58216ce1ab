#pragma once
// A figure is three files side by side: the data (CSV), the gnuplot script that draws it, and the
// PNG the script makes, so a user can restyle the plot without re-running the tool.

#include <filesystem>
#include <string>

namespace ugm::apps {

struct GnuplotFigure {
  std::string name;        // file stem: <name>.csv, <name>.gp, <name>.png
  std::string csv;         // with a header line
  std::string script_body; // plotting commands; the terminal, output and CSV settings are added
};

// Writes the CSV and script into `directory` and runs gnuplot there. Returns the PNG path; if
// gnuplot is missing or fails, throws with the command to run by hand (the CSV and script stay).
std::filesystem::path draw(const GnuplotFigure& figure, const std::filesystem::path& directory);

}  // namespace ugm::apps
