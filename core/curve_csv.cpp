#include "core/curve_csv.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/number_text.hpp"
#include "core/units.hpp"

namespace ugm {

namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  for (char c : line) {
    if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else if (c != '\r') {
      field += c;
    }
  }
  fields.push_back(field);
  for (auto& f : fields) {  // lab software pads with blanks
    const auto first = f.find_first_not_of(" \t");
    const auto last = f.find_last_not_of(" \t");
    f = first == std::string::npos ? std::string() : f.substr(first, last - first + 1);
  }
  return fields;
}

// strtod that must consume the whole field: "1.2kN" or "" is not a number.
bool parse_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno != ERANGE && std::isfinite(value);
}

}  // namespace

CurveSamples read_curve_csv(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(name + ": cannot be read (the curve file named by the experiment)");
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument(name + ": line 1: empty file; expected the header displacement_mm,force_kN");
  const std::vector<std::string> header = split_fields(line);
  int displacement_column = -1, force_column = -1;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (header[c] == "displacement_mm") displacement_column = static_cast<int>(c);
    if (header[c] == "force_kN") force_column = static_cast<int>(c);
  }
  for (const auto& [column, wanted] : {std::pair{displacement_column, "displacement_mm"}, std::pair{force_column, "force_kN"}})
    if (column < 0)
      throw std::invalid_argument(name + ": line 1: header '" + line + "' has no column '" + wanted +
                                  "'; expected displacement_mm,force_kN");

  CurveSamples out;
  const std::size_t needed = static_cast<std::size_t>(std::max(displacement_column, force_column)) + 1;
  for (int line_number = 2; std::getline(in, line); ++line_number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // trailing blank lines
    const std::vector<std::string> fields = split_fields(line);
    const std::string where = name + ": line " + std::to_string(line_number) + ": ";
    if (fields.size() < needed)
      throw std::invalid_argument(where + "'" + line + "' has " + std::to_string(fields.size()) + " fields; expected at least " +
                                  std::to_string(needed) + " (displacement_mm and force_kN)");
    double displacement_mm = 0.0, force_kN = 0.0;
    if (!parse_number(fields[displacement_column], displacement_mm))
      throw std::invalid_argument(where + "column 'displacement_mm': value '" + fields[displacement_column] + "' is not a number");
    if (!parse_number(fields[force_column], force_kN))
      throw std::invalid_argument(where + "column 'force_kN': value '" + fields[force_column] + "' is not a number");
    if (force_kN < 0.0)
      throw std::invalid_argument(where + "column 'force_kN': value " + fields[force_column] + "; expected a force >= 0");
    const double displacement_m = units::mm_to_m(displacement_mm);
    if (!out.displacement_m.empty() && displacement_m < out.displacement_m.back())
      throw std::invalid_argument(where + "column 'displacement_mm': value " + fields[displacement_column] + " after " +
                                  number_text(units::m_to_mm(out.displacement_m.back())) +
                                  "; displacement must not decrease from row to row");
    out.displacement_m.push_back(displacement_m);
    out.force_N.push_back(units::kN_to_N(force_kN));
  }
  if (out.displacement_m.empty()) throw std::invalid_argument(name + ": no data rows after the header; expected one row per sample");
  return out;
}

}  // namespace ugm
