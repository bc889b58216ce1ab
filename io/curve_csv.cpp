#include "io/curve_csv.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "io/input_file.hpp"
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

// Some spreadsheet exports start with a UTF-8 byte-order mark; it is not part of the first name.
void strip_byte_order_mark(std::string& line) {
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
}

}  // namespace

CurveSamples read_curve_csv(const std::filesystem::path& file) {
  std::ifstream in = open_regular_file(file, "the curve file named by the experiment");
  return parse_curve_csv(in, file.string());
}

CurveSamples parse_curve_csv(std::istream& in, const std::string& name) {
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument(name + ": line 1: empty file; expected the header displacement_mm,force_kN");
  strip_byte_order_mark(line);
  const std::vector<std::string> header = split_fields(line);
  int displacement_column = -1, force_column = -1;
  for (std::size_t c = 0; c < header.size(); ++c) {
    for (std::size_t earlier = 0; earlier < c; ++earlier)
      if (!header[c].empty() && header[earlier] == header[c])  // unnamed columns (trailing commas) are ignored
        throw std::invalid_argument(name + ": line 1: column " + std::to_string(c + 1) + " '" + brief(header[c]) +
                                    "' repeats column " + std::to_string(earlier + 1) + "; expected each column name once");
    if (header[c] == "displacement_mm") displacement_column = static_cast<int>(c);
    if (header[c] == "force_kN") force_column = static_cast<int>(c);
  }
  for (const auto& [column, wanted] : {std::pair{displacement_column, "displacement_mm"}, std::pair{force_column, "force_kN"}})
    if (column < 0)
      throw std::invalid_argument(name + ": line 1: header '" + brief(line) + "' has no column '" + wanted +
                                  "'; expected displacement_mm,force_kN");

  CurveSamples out;
  for (int line_number = 2; std::getline(in, line); ++line_number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // trailing blank lines
    const std::vector<std::string> fields = split_fields(line);
    const std::string where = name + ": line " + std::to_string(line_number) + ": ";
    // A row with more fields than the header is usually a decimal comma (0,008,0,992): reading the
    // first two fields would silently turn it into other numbers.
    if (fields.size() != header.size())
      throw std::invalid_argument(where + "'" + brief(line) + "' has " + std::to_string(fields.size()) + " fields; expected " +
                                  std::to_string(header.size()) + " as in the header (decimal point '.', fields separated by ',')");
    double displacement_mm = 0.0, force_kN = 0.0;
    if (!parse_number(fields[displacement_column], displacement_mm))
      throw std::invalid_argument(where + "column 'displacement_mm': value '" + brief(fields[displacement_column]) + "' is not a number");
    if (!parse_number(fields[force_column], force_kN))
      throw std::invalid_argument(where + "column 'force_kN': value '" + brief(fields[force_column]) + "' is not a number");
    if (force_kN < 0.0)
      throw std::invalid_argument(where + "column 'force_kN': value " + brief(fields[force_column]) + "; expected a force >= 0");
    if (force_kN > max_curve_force_kN)
      throw std::invalid_argument(where + "column 'force_kN': value " + brief(fields[force_column]) + "; expected at most " +
                                  number_text(max_curve_force_kN) + " kN (no compression machine for this test applies more)");
    if (!(std::abs(displacement_mm) <= max_curve_displacement_mm))
      throw std::invalid_argument(where + "column 'displacement_mm': value " + brief(fields[displacement_column]) +
                                  "; expected a magnitude of at most " + number_text(max_curve_displacement_mm) +
                                  " mm (longer than any mould)");
    const double displacement_m = units::mm_to_m(displacement_mm);
    if (!out.displacement_m.empty() && displacement_m < out.displacement_m.back())
      throw std::invalid_argument(where + "column 'displacement_mm': value " + brief(fields[displacement_column]) + " after " +
                                  number_text(units::m_to_mm(out.displacement_m.back())) +
                                  "; displacement must not decrease from row to row");
    out.displacement_m.push_back(displacement_m);
    out.force_N.push_back(units::kN_to_N(force_kN));
  }
  if (out.displacement_m.empty()) throw std::invalid_argument(name + ": no data rows after the header; expected one row per sample");
  return out;
}

}  // namespace ugm
