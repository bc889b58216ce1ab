#include "io/vtk_snapshot.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"

namespace ugm {

void write_vtk_snapshot(const std::filesystem::path& file, const DemSystem& system) {
  const Particles& p = system.particles();
  const std::size_t n = p.size();
  std::vector<double> max_force(n, 0.0);
  for (const auto& f : system.pair_forces()) {
    max_force[f.i] = std::max(max_force[f.i], f.normal_force_N);
    max_force[f.j] = std::max(max_force[f.j], f.normal_force_N);
  }
  std::string s;
  s.reserve(n * 160);
  char line[200];
  s += "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  std::snprintf(line, sizeof line, "<Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"%zu\">\n", n, n);
  s += line;
  s += "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\" Name=\"position_m\">\n";
  for (std::size_t i = 0; i < n; ++i) std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", p.x[i], p.y[i], p.z[i]), s += line;
  s += "</DataArray>\n</Points>\n<PointData Scalars=\"radius_m\">\n";
  s += "<DataArray type=\"Float64\" Name=\"radius_m\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) std::snprintf(line, sizeof line, "%.9g\n", p.radius[i]), s += line;
  s += "</DataArray>\n<DataArray type=\"Int32\" Name=\"fractured\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) s += p.fractured[i] ? "1\n" : "0\n";
  s += "</DataArray>\n<DataArray type=\"Float64\" Name=\"max_contact_force_N\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) std::snprintf(line, sizeof line, "%.6g\n", max_force[i]), s += line;
  s += "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity_m_per_s\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) std::snprintf(line, sizeof line, "%.6g %.6g %.6g\n", p.vx[i], p.vy[i], p.vz[i]), s += line;
  s += "</DataArray>\n</PointData>\n<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) s += std::to_string(i) + "\n";
  s += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) s += std::to_string(i + 1) + "\n";
  s += "</DataArray>\n</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  write_file_atomically(file, s);
}

}  // namespace ugm
