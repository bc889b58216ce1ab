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

// How the specimen is built (the factors of the specimen-scatter ablation, issue 14). The fields'
// defaults are packing-v2's single pour (`legacy()`), which is also what an absent field of a record
// means; `laboratory()` is the laboratory-like preparation that the ablation chose
// (results/specimen-scatter.md) and a run's default (RunOptions), packing-v4: 4 layers, a 2.5 kPa levelling plate
// (19.6 N over the 100 mm mould: a 2 kg cover plate), settled towards 0.1 mm/s RMS before hand-over
// (until the RMS speed stops falling: a few rattlers leave single-size specimens at 1-10 mm/s),
// mu_dep tuned to within 0.002 of the target porosity, the top struck off at a quarter of the
// largest diameter, the stiffening in 10 steps per decade of at most 500 steps each (packing-v3:
// one per decade of at most 2500).
struct PreparationSpec {
  // The mould is filled in this many layers of equal mass and equal gradation (the sizes, largest
  // first, are dealt out to the layers in turn), each inserted over the settled one below, deposited
  // and settled before the next ("filled into the cylinder uniformly layer by layer").
  int layers = 1;
  // A plate resting on the last layer while it settles, stiffens and is handed over; its underside
  // is the top surface the porosity is measured to (MODEL.md §7: a surface that agrees with the head
  // at the preload; measured on 8 single-size seeds, the porosity to the head at the preload is
  // 0.001-0.005 lower). Given as the pressure it exerts (so that one plate suits every mould: a
  // 20 N plate, right for the 100 mm mould, pressed the 50 mm test moulds at 10 kPa and made their
  // packings collapse at hand-over), or as its weight; at most one of the two. Both 0: no plate, the
  // top is the highest sphere top (packing-v2).
  double levelling_plate_kPa = 0.0;
  double levelling_plate_N = 0.0;
  double plate_weight_N(double mould_radius_m) const;
  // With the plate: after the stiffening, the plate is pressed down by this load (at the real law,
  // the deposition friction) until the packing is at rest, then back to its weight; the top
  // surface is the plate's underside under this load. 0: no bedding (an ablation factor: bedding
  // at 5 kN made the scatter worse, the top springing back when the load came off).
  double bedding_load_N = 0.0;
  // Settled before hand-over: relaxed at the real law until the RMS speed is below this (the
  // stiffening leaves about 1-2 cm/s), or stops falling (by 5 % per 5000 steps: dense specimens
  // keep a few rattlers at about 3 cm/s RMS), or 1 s. 0: the fixed short relaxations of packing-v2.
  double handover_rms_speed_m_per_s = 0.0;
  // > 0: deposit once with this mu_dep instead of tuning it to the target porosity (an ablation
  // factor: how much of the scatter the per-seed tuning brings).
  double fixed_deposition_friction = 0.0;
  // mu_dep is tuned until the porosity lies within this of the target (MODEL.md §7). packing-v2:
  // 0.0075, half the +-0.015 acceptance. The porosity the head meets at the preload follows it and
  // the compression at Pmax follows that (r = 0.90 over 8 laboratory-like seeds at 0.0075), so the
  // laboratory-like preparation tunes closer (results/specimen-scatter.md).
  double porosity_tolerance = 0.0075;
  // After the last layer has settled, the top is struck off: a sphere whose top stands more than
  // this fraction of the largest diameter above the median surface is moved into the lowest hollow
  // (what a laboratory does by hand; the ones left proud by the pour made the soft specimens of the
  // ablation, results/specimen-scatter.md). 0: no strike-off.
  double strike_off_fraction_of_largest_diameter = 0.0;
  // Each stiffening stage (the law from the deposition softening to the real one in decades, or
  // stiffening_substages steps per decade) and each last relaxation runs until the packing is at
  // rest (1 mm/s RMS), its RMS speed stops falling (by 5 % per 5000 steps), or this many steps.
  // 2500 (packing-v2 and v3) leaves a dense specimen moving at 7-20 cm/s RMS after the decades, its
  // plate still rising when the porosity is measured (dense_50kN seed 1: 0.4394 when tuned, 0.4601
  // after the hand-over settle).
  int stiffening_steps = 2500;
  // From the stiffening on, a viscous drag on every sphere (DemSystem::set_settling_drag), per s:
  // the local damping stops a sphere only through the forces on it, so the small spheres of a dense
  // specimen that the stiffening throws into the voids keep flying across them. 0: none.
  double settling_drag_per_s = 0.0;
  // Each decade of the stiffening in this many geometric steps, each relaxed (up to
  // stiffening_steps): a decade at once multiplies every force by 10 over the overlaps of the softer
  // law, whose overlaps are (1e4)^(2/3), about 460, times the real law's at the same force (Hertz):
  // the packing and its plate are thrown up (dense_50kN seed 1:
  // 0.1-0.19 m/s RMS after the decades, the plate 5 mm higher, porosity 0.431 for 0.413 with 10
  // steps of 500 at the same mu_dep; results/specimen-scatter.md). 1: decades (packing-v2 and v3);
  // 10 of at most 500 steps each: packing-v4.
  int stiffening_substages = 1;

  static PreparationSpec legacy() { return {1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0075, 0.0}; }
  static PreparationSpec laboratory() { return {4, 2.5, 0.0, 0.0, 1e-4, 0.0, 0.002, 0.25, 500, 0.0, 10}; }
  // packing-v3's laboratory-like preparation: the same, stiffened in decades.
  static PreparationSpec laboratory_in_decades() { return {4, 2.5, 0.0, 0.0, 1e-4, 0.0, 0.002, 0.25}; }
  bool is_legacy() const {
    return layers == 1 && levelling_plate_kPa == 0.0 && levelling_plate_N == 0.0 && bedding_load_N == 0.0 && handover_rms_speed_m_per_s == 0.0 &&
           fixed_deposition_friction == 0.0 && porosity_tolerance == 0.0075 && strike_off_fraction_of_largest_diameter == 0.0 &&
           stiffening_steps == 2500 && settling_drag_per_s == 0.0 &&
           stiffening_substages == 1;
  }
  void validate() const;  // throws std::invalid_argument naming the field and the value
};

struct SpecimenSpec {
  SizeSource sizes;
  double solid_mass_kg;
  double density_kg_m3 = 2650.0;
  double mould_radius_m = 0.05;
  double target_porosity = 0.0;        // within 0.9 R (required: prepare_packing refuses 0)
  std::uint64_t packing_seed = 1;
  double reference_modulus_Pa = 45e9;  // the packing is made at this E; runs at other E relax on loading
  double friction = 0.7;               // restored after deposition
  double wall_friction = 0.7;
  double poisson_ratio = 0.15;
  PreparationSpec preparation;
};

struct Packing {
  std::vector<double> x_m, y_m, z_m, radius_m;
  double porosity = 0.0;               // within 0.9 R, bottom plate to the top surface
  double top_m = 0.0;                  // the top surface: the levelling plate's underside, else the highest sphere top
  double handover_rms_speed_m_per_s = 0.0;  // when the packing was handed over
  double deposition_friction = 0.0;    // mu_dep that produced it
  int attempts = 0;                    // depositions tried
  std::uint64_t steps = 0;             // all deposition steps
  double wall_s = 0.0;
  std::string generator_version;
};

// v2: deposition always starts from the response model's mu_dep. v1 started from the mu_dep of the
// last packing cached for the same experiment, so a specimen depended on what the cache had seen
// (and on which of K parallel seeds finished first), not on its spec and seed alone.
// v3: the preparation of PreparationSpec (layers, levelling plate, settled hand-over); a v2
// packing is a v3 one with PreparationSpec::legacy().
// v4: the stiffening in sub-stages (stiffening_substages > 1), and mu_dep's first guess from what
// the sub-staged specimens answered.
inline constexpr const char* packing_generator_version = "packing-v2";
inline constexpr const char* layered_packing_generator_version = "packing-v3";
inline constexpr const char* substaged_packing_generator_version = "packing-v4";
const char* generator_version_of(const PreparationSpec& preparation);

// Diameters of the specimen in creation order (a function of the spec and packing seed only).
std::vector<double> specimen_diameters(const SpecimenSpec& spec);

using ProgressSink = std::function<void(const std::string&)>;

Packing prepare_packing(const SpecimenSpec& spec, const ProgressSink& progress = {});

}  // namespace ugm
