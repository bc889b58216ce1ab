#pragma once
// Reader of a measured curve file, rN_curve.csv of ../shared/DATA.md: a header line naming the
// columns `displacement_mm` and `force_kN` (in any order; other columns are ignored), then one row
// per sample. Errors name the file, the line, the column and the value (std::invalid_argument).

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

namespace ugm {

struct CurveSamples {
  std::vector<double> displacement_m;  // as written (piston position or compression)
  std::vector<double> force_N;
};

// Bounds of ours beyond DATA.md, on magnitudes no test of a 100 mm mould can reach: a force above
// 10 MN (a stress above 1.2 GPa on the specimen) or a displacement beyond 1 m is a unit or format
// error, not data.
inline constexpr double max_curve_force_kN = 1e4;
inline constexpr double max_curve_displacement_mm = 1e3;

// Rules of DATA.md: every row has both columns as numbers, displacement does not decrease from row
// to row, force is not negative, and there is at least one row. Also: every row has as many fields
// as the header (a decimal comma would otherwise shift the columns), no column name appears twice,
// the magnitudes above; a UTF-8 byte-order mark and CRLF line ends are accepted.
CurveSamples read_curve_csv(const std::filesystem::path& file);
// The same rules on a stream; `name` is the file name the messages give (the fuzz target feeds
// it bytes without a file).
CurveSamples parse_curve_csv(std::istream& in, const std::string& name);

}  // namespace ugm
