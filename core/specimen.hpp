#pragma once
// Specimen preparation (MODEL.md §7): sizes from the specimen mass, a loose non-overlapping column,
// deposition under gravity to a target porosity, relaxation at the real stiffness.
//
// A plain frictional pour is far too loose with rotations locked (peers: 0.55 single size, 0.51
// dense). Decision (MODEL.md §7): deposit with a lower friction mu_dep, tuned by bracketing and
// interpolation until the porosity within 0.9 R lands on the target, then restore mu and relax.
// Deposition uses softened contacts (F -> s F with s = 1e-3, so the step is 31.6x larger), a
// larger local damping (0.3), and stiffens in decades to the real law before the final relaxation,
// as ../shared/peers/lammps/in.D_prep does.

#include <cstdint>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "core/dem_system.hpp"
#include "core/volume_gradation.hpp"

namespace ugm {

struct EqualSpheres {
  double diameter_m;
};
using SizeSource = std::variant<EqualSpheres, VolumeGradation>;

struct SpecimenSpec {
  SizeSource sizes;
  double solid_mass_kg;
  double density_kg_m3 = 2650.0;
  double mould_radius_m = 0.05;
  double target_porosity = 0.0;        // within 0.9 R (required: prepare_packing refuses 0)
  double porosity_tolerance = 0.0075;  // half the issue's +-0.015 acceptance; porosity(mu_dep) is noisy
  std::uint64_t packing_seed = 1;
  double reference_modulus_Pa = 45e9;  // the packing is made at this E; runs at other E relax on loading
  double friction = 0.7;               // restored after deposition
  double wall_friction = 0.7;
  double poisson_ratio = 0.15;
};

struct Packing {
  std::vector<double> x_m, y_m, z_m, radius_m;
  double porosity = 0.0;               // within 0.9 R, plate to top
  double top_m = 0.0;
  double deposition_friction = 0.0;    // mu_dep that produced it
  int attempts = 0;                    // depositions tried
  std::uint64_t steps = 0;             // all deposition steps
  double wall_s = 0.0;
  std::string generator_version;
};

// v2: deposition always starts from the response model's mu_dep. v1 started from the mu_dep of the
// last packing cached for the same experiment, so a specimen depended on what the cache had seen
// (and on which of K parallel seeds finished first), not on its spec and seed alone.
inline constexpr const char* packing_generator_version = "packing-v2";

// Diameters of the specimen in creation order (a function of the spec and packing seed only).
std::vector<double> specimen_diameters(const SpecimenSpec& spec);

using ProgressSink = std::function<void(const std::string&)>;

Packing prepare_packing(const SpecimenSpec& spec, const ProgressSink& progress = {});

}  // namespace ugm
