#pragma once
// Reader of a measured curve file, rN_curve.csv of ../shared/DATA.md: a header line naming the
// columns `displacement_mm` and `force_kN` (in any order; other columns are ignored), then one row
// per sample. Errors name the file, the line, the column and the value (std::invalid_argument).

#include <filesystem>
#include <vector>

namespace ugm {

struct CurveSamples {
  std::vector<double> displacement_m;  // as written (piston position or compression)
  std::vector<double> force_N;
};

// Rules of DATA.md: every row has both columns as numbers, displacement does not decrease from row
// to row, force is not negative, and there is at least one row.
CurveSamples read_curve_csv(const std::filesystem::path& file);

}  // namespace ugm
