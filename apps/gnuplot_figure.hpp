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

// A gnuplot string literal that holds `text` as it is, whatever a data file put in it. Single
// quotes, because gnuplot expands neither backquotes (shell commands) nor @macros inside them.
// A quote inside becomes the typographic apostrophe U+2019, which looks the same in the figure:
// gnuplot's own escape, a doubled quote, is misread by its lexer when two follow each other
// ('a '''' b' ends the string early; measured with gnuplot 5.4). Control characters (a newline
// would end the command and start another) become '?'. Every text that is not a literal of ours goes
// into a script through this (titles, keys, series names, file names).
std::string gnuplot_string(const std::string& text);

// Writes the CSV and script into `directory` and runs gnuplot there. Returns the PNG path; if
// gnuplot is missing or fails, throws with the command to run by hand (the CSV and script stay).
std::filesystem::path draw(const GnuplotFigure& figure, const std::filesystem::path& directory);

}  // namespace ugm::apps
