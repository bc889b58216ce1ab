#pragma once
// Particle snapshots as VTK XML PolyData (.vtp, ASCII) that ParaView opens: one vertex per
// particle with radius (glyph by it), fractured flag, largest contact normal force and velocity.

#include <filesystem>

#include "core/dem_system.hpp"

namespace ugm {

void write_vtk_snapshot(const std::filesystem::path& file, const DemSystem& system);

}  // namespace ugm
