#include "apps/run_outputs.hpp"

#include <cstdio>
#include <iostream>
#include <sstream>

#include "apps/gnuplot_figure.hpp"
#include "io/atomic_file.hpp"
#include "core/units.hpp"

namespace ugm::apps {

std::string curve_csv(const RunResult& r) {
  std::ostringstream s;
  s << "compression_mm,force_kN,time_s,inertial_number,head_speed_mm_per_s,fractured,phase\n";
  char line[200];
  for (const auto& c : r.compression.curve) {
    std::snprintf(line, sizeof line, "%.6f,%.6f,%.8f,%.4e,%.4f,%d,%s\n", units::m_to_mm(c.compression_m),
                  units::N_to_kN(c.force_N), c.time_s, c.inertial_number, units::m_to_mm(c.head_speed_m_per_s),
                  c.fractured, c.unloading ? "unloading" : "loading");
    s << line;
  }
  return s.str();
}

std::string fractures_csv(const RunResult& r) {
  std::ostringstream s;
  s << "particle,time_s,compression_mm,x_mm,y_mm,z_mm,diameter_mm,contact,normal_force_N,critical_force_N\n";
  char line[240];
  for (const auto& f : r.fractures) {
    std::snprintf(line, sizeof line, "%u,%.8f,%.6f,%.4f,%.4f,%.4f,%.4f,%s,%.3f,%.3f\n", f.particle, f.time_s,
                  f.compression_mm, f.x_mm, f.y_mm, f.z_mm, f.diameter_mm, f.contact.c_str(), f.normal_force_N,
                  f.critical_force_N);
    s << line;
  }
  return s.str();
}

void write_run_outputs(const std::filesystem::path& folder, const RunResult& result) {
  std::filesystem::create_directories(folder);
  write_file_atomically(folder / "curve.csv", curve_csv(result));
  write_file_atomically(folder / "fractures.csv", fractures_csv(result));
  write_file_atomically(folder / "summary.json", result.summary_json().dump(2) + "\n");
  char title[200];
  std::snprintf(title, sizeof title, "%s: P_z(u_z), Bg %.2f %%, %zu particles", result.experiment_id.c_str(),
                result.bg_percent, result.n_particles);
  try {
    draw({"curve", curve_csv(result),
          "set title " + gnuplot_string(title) + " noenhanced\nset xlabel 'compression u_z (mm)'\n"
          "set ylabel 'head force P_z (kN)'\nplot 'curve.csv' using 1:2 with lines lw 2 title 'DEM'\n"},
         folder);
  } catch (const std::exception& error) {
    std::cerr << "warning: " << error.what() << "\n";
  }
}

}  // namespace ugm::apps
