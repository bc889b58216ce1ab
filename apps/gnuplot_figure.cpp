#include "apps/gnuplot_figure.hpp"

#include <cstdlib>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/safe_file_stem.hpp"

namespace ugm::apps {

namespace {
std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}
}  // namespace

std::string gnuplot_string(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\'') quoted += "\u2019";
    else if (byte < 0x20 || byte == 0x7f) quoted += '?';
    else quoted += c;
  }
  return quoted + "'";
}

std::filesystem::path draw(const GnuplotFigure& figure, const std::filesystem::path& directory) {
  // The name is part of the script (output, data file, a comment line), so it must be a plain stem.
  if (!is_safe_file_stem(figure.name))
    throw std::invalid_argument("figure name \"" + figure.name.substr(0, 120) + "\": expected " + safe_file_stem_rule);
  std::filesystem::create_directories(directory);
  const std::string csv_name = figure.name + ".csv";
  const std::string png_name = figure.name + ".png";
  const std::string script_name = figure.name + ".gp";
  write_file_atomically(directory / csv_name, figure.csv);
  const std::string script =
      "# Draws " + png_name + " from " + csv_name + "; edit and run `gnuplot " + script_name + "`.\n"
      "set terminal pngcairo size 1000,700 enhanced font 'Sans,11'\n"
      "set output " + gnuplot_string(png_name) + "\n"
      "set datafile separator ','\n"
      "set key autotitle columnhead noenhanced\n"
      "set grid\n" +
      figure.script_body;
  write_file_atomically(directory / script_name, script);
  const std::string command = "cd " + shell_quote(directory.string()) + " && gnuplot " +
                              shell_quote(script_name) + " 2>&1";
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    throw std::runtime_error("gnuplot not found (install gnuplot-nox); wrote " +
                             (directory / script_name).string() + ", run it with gnuplot to draw " + png_name);
  if (std::system(command.c_str()) != 0)
    throw std::runtime_error("gnuplot failed on " + (directory / script_name).string());
  return directory / png_name;
}

}  // namespace ugm::apps
