#pragma once
// The DEM engine: spheres in the rigid mould, translation only (rotations locked, MODEL.md §2),
// gravity, PFC local damping, the contact laws of §3-§4, failure (§5) and weakening (§6).
//
// One step is the leapfrog of PFC, in which local damping is defined:
//   forces at x(t) from the contact histories and v(t - dt/2),
//   v(t + dt/2) = v(t - dt/2) + dt (F - zeta |F| sign(v(t - dt/2))) / m, per component (eqs. 1-2),
//   x(t + dt) = x(t) + dt v(t + dt/2).
// Forces are computed per contact into the contact's own record, then summed onto particles in a
// fixed order, so a run is bit-identical for any number of OpenMP threads (STYLE.md).

#include <algorithm>
#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/cell_grid.hpp"
#include "core/contact_pair.hpp"
#include "core/hertz_mindlin_law.hpp"
#include "core/balanced_shares.hpp"
#include "core/spatial_order.hpp"
#include "core/mould.hpp"
#include "core/normal_law.hpp"
#include "core/particles.hpp"
#include "core/tangential_law.hpp"
#include "core/thread_tuner.hpp"
#include "core/weakening.hpp"
#include "core/failure_law.hpp"

namespace ugm {

// The contact law the engine runs. `paper` is MODEL.md's (§3-4) against rigid walls, the one every
// study uses. `hertz_mindlin` is the peers' law (hertz_mindlin_law.hpp), here to check the engine
// against LIGGGHTS on one packing: it reads `restitution` and `walls` below, fracture and weakening
// act on its normal force as on the paper's, and local damping stays the engine's (the peers have
// none: set local_damping to 0 to match them).
enum class ContactModel { paper, hertz_mindlin };

struct MaterialParameters {
  double poisson_ratio = 0.15;
  double friction = 0.7;           // mu, particle-particle
  double wall_friction = 0.7;      // mu_wall (MODEL.md §4 decision: a parameter, default as mu)
  double local_damping = 0.1;      // zeta during loading (MODEL.md §2)
  double gravity_m_per_s2 = 9.81;
  NormalLawConstants normal_constants{};
  ContactModel contact_model = ContactModel::paper;
  double restitution = 0.5;                             // hertz_mindlin: e, at every contact
  ElasticSolid walls{rigid_wall_modulus_Pa, 0.3};       // hertz_mindlin: the walls' elasticity
};

struct FractureEvent {
  std::uint32_t particle;
  double time_s;
  double head_z_m;
  double x_m, y_m, z_m;
  double diameter_m;
  ContactKind contact;
  std::uint32_t partner;           // the other particle for a particle contact
  double normal_force_N;
  double critical_force_N;
};

struct WallForces {
  double head_N = 0.0;             // force the particles push the head up with (P_z)
  double plate_N = 0.0;            // force on the bottom plate
  double cylinder_radial_N = 0.0;  // sum of radial normal forces on the mould
  int head_contacts = 0;
};

// The skin of a packing that creeps (settling at the real law, a test under load): a quarter of the
// smallest diameter, at most 1 mm.
inline double creeping_skin_m(double smallest_diameter_m) { return std::min(1e-3, 0.25 * smallest_diameter_m); }

class DemSystem {
 public:
  DemSystem(Particles particles, const MaterialParameters& material, const Mould& mould, double skin_m);

  // Contact failure (the base law: Weibull's) and what follows it; without this call nothing
  // fractures. Quantiles are per particle, in (0, 1). The pointed-to objects must outlive the system.
  void enable_failure(const FailureLaw& failure, const Weakening& weakening, const std::vector<double>& quantiles);

  // Deposition softening: every contact law becomes F(h) -> s F(h) (E and Fs scaled together, so
  // hs, h1 and hL stay put); s = 1 is the real law.
  // Changing the scale also forgets every contact's history: overlaps reached under a softer law are
  // not plastic deformation, and must not become it under the real one.
  void set_law_scale(double scale);
  void forget_contact_histories();
  double law_scale() const { return law_scale_; }
  void set_friction(double particle_friction, double wall_friction);
  void set_local_damping(double zeta) { material_.local_damping = zeta; }
  // A viscous drag on every particle's velocity, dv/dt = -c v, for settling a specimen only (never
  // in a test: MODEL.md's damping is the local one). Local damping acts through the unbalanced
  // force alone, so a small sphere in free flight across a void, with no force but its weight,
  // keeps its horizontal speed: a dense specimen keeps hundreds of such rattlers at 0.1-1 m/s.
  // 0: none (the default).
  void set_settling_drag(double per_s) { settling_drag_per_s_ = per_s; }
  // The Verlet skin (a pair is a candidate within r_i + r_j + skin): wide while particles fall,
  // narrow once they creep. An open candidate adds exact zeros to the forces and carries no history,
  // so the skin changes what a step costs, never what it computes.
  void set_skin(double skin_m);

  void step(double dt_s);
  // Takes the velocities as those at the present positions, as velocity Verlet does (LIGGGHTS's and
  // LAMMPS's `fix nve`), where the leapfrog takes them as half a step back: the next step moves no
  // tangential spring (nothing has moved yet) and kicks by half a step. Later steps of the two
  // schemes are the same, so a run set up so follows theirs step for step (bench/hertz_crosscheck.cpp).
  void start_from_current_velocities() { velocities_are_current_ = true; }

  // The OpenMP threads of a step: a team of `threads` (the default: OpenMP's, at construction), and
  // with `adaptive` one thread alone for as long as it measures faster (a busy machine, thread_tuner.hpp).
  void set_threads(int threads, bool adaptive = true);
  const ThreadTuner& thread_tuner() const { return thread_tuner_; }

  // The particles in the order they were given (indices here, in fractures() and pair_forces() are
  // that order's). The engine keeps them in a spatial order (spatial_order.hpp), with every sum
  // taken in the given order, so the order changes where data lie, never a result. This copy is
  // brought up to date by the call: a reference kept from before a step shows the state before it.
  const Particles& particles() const;
  // The particles as the engine holds them, for scans whose result does not depend on the order
  // (a test of every particle, a largest value), which spare particles() its copy; caller_index
  // gives a particle's index in the caller's order.
  const Particles& particles_in_engine_order() const { return particles_; }
  std::uint32_t caller_index(std::uint32_t engine_index) const { return original_index_[engine_index]; }
  Mould& mould() { return mould_; }
  const Mould& mould() const { return mould_; }
  const MaterialParameters& material() const { return material_; }
  double time_s() const { return time_s_; }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t neighbour_rebuilds() const { return rebuilds_; }
  std::size_t candidate_pair_count() const { return pair_i_.size(); }  // within r_i + r_j + skin at the last build
  double skin_m() const { return skin_m_; }
  const WallForces& wall_forces() const { return wall_forces_; }
  const std::vector<FractureEvent>& fractures() const { return fractures_; }
  std::size_t contact_count() const;  // pairs and walls with positive overlap

  // Energies (J): kinetic at the half step, gravitational (z from the plate), elastic in the
  // normal and tangential springs.
  double kinetic_energy_J() const;
  double gravitational_energy_J() const;
  double elastic_energy_J() const;

  // Normal force of each touching pair, for snapshots: (i, j, F_N).
  struct PairForce {
    std::uint32_t i, j;
    double normal_force_N;
  };
  std::vector<PairForce> pair_forces() const;

 private:
  // The law and history of one candidate pair, read and written only while the pair touches or
  // has a history to clear: the step's scan over every candidate reads the compact arrays below.
  struct PairContact {
    NormalLaw law;
    double radius_factor;          // the failure law's factor of F_C at this R0 (Weibull: R0^(2-3/m))
    NormalHistory normal{};        // h_max and its cached h_p (the law's history, kept whole)
    Eigen::Vector3d tangential_N = Eigen::Vector3d::Zero();
    double tangential_stiffness = 0.0;
    double normal_force_N = 0.0;
  };
  struct WallContact {
    NormalHistory normal{};
    Eigen::Vector3d tangential_N = Eigen::Vector3d::Zero();
    double tangential_stiffness = 0.0;
    double normal_force_N = 0.0;
    bool breaks = false;
    Eigen::Vector3d shear_m = Eigen::Vector3d::Zero();  // the Hertz-Mindlin model's shear displacement
  };
  // What a wall contact gives the particle loop, so it need not read the record back. The force
  // is returned, not added through a reference, so the loop's sum stays in registers.
  struct WallTouch {
    Eigen::Vector3d force_N;       // on the particle: normal and tangential
    double normal_force_N = 0.0;
    bool breaks = false;
  };
  // pair_flags_: the record holds a history (to be cleared when the pair opens), and which of the
  // two particles reached its critical force this step.
  static constexpr std::uint8_t pair_has_history = 1, pair_breaks_i = 2, pair_breaks_j = 4;
  static constexpr int wall_count = 3;  // plate, cylinder, head

  NormalLaw pair_law(std::uint32_t i, std::uint32_t j) const;
  NormalLaw wall_law(std::uint32_t i) const;
  bool hertz_mindlin() const { return material_.contact_model == ContactModel::hertz_mindlin; }
  HertzMindlinLaw hertz_pair_law(std::uint32_t i, std::uint32_t j) const;
  HertzMindlinLaw hertz_wall_law(std::uint32_t i) const;
  void refresh_hertz_laws();
  void rebuild_neighbours();
  void compute_forces(double dt_s);
  // One instance per contact model, so that the paper's carries no test of the other's.
  template <bool hertz>
  void compute_forces_of(double dt_s);
  template <bool hertz>
  int pair_forces(double dt_s);  // returns whether a pair reached a critical force
  void apply_fractures();
  void refresh_laws_of(std::uint32_t particle);
  // The overlap of particle i with a wall, or a negative number when it is clear of it: the cheap
  // test of every particle and wall each step, inlined in the particle loop so that the common
  // case (no contact) costs no call; wall_contact then does the contact's work.
  double wall_overlap(std::uint32_t i, int wall) const;
  template <bool hertz>
  WallTouch wall_contact(std::uint32_t i, int wall, double overlap, double dt_s);
  void clear_wall_contact(int wall, std::uint32_t i);

  Particles particles_;  // in the engine's (spatial) order
  // original_index_[engine index] = the caller's index; engine_index_ the inverse.
  std::vector<std::uint32_t> original_index_, engine_index_;
  // 1 / mass, in the engine's order: the engine never changes a mass, and a division per particle
  // per step cost more than the kick it serves.
  std::vector<double> inverse_mass_;
  mutable Particles caller_view_;  // particles_ in the caller's order, for particles()
  mutable bool caller_view_current_ = false;
  // Pair indices ordered by the pair's particles in the caller's order: the order of the sums
  // over pairs (each particle's incidence, fractures, energies) before the engine kept its own.
  std::vector<std::uint32_t> pairs_in_caller_order_;
  // The step's three loops split their range into one contiguous share a thread, sized by what
  // the shares cost last step (balanced_shares.hpp): with the particles in spatial order a share is
  // a region, so each thread's particles, pairs and forces stay in its core's cache. Chunks handed
  // out as threads came free (OpenMP's dynamic schedule) moved every cache line between the cores
  // each step: 2 threads ran at x1.03 of one on the D packing. A core slowed by another process is
  // the thread tuner's (thread_tuner.hpp).
  BalancedLoop<int> pair_loop_, particle_loop_;  // each returns whether a contact reached its F_C
  BalancedLoop<double> move_loop_;               // returns the largest squared drift since the build
  MaterialParameters material_;
  ThreadTuner thread_tuner_;
  bool adaptive_threads_ = true;
  int step_threads_ = 1;  // the threads of the step in progress
  double settling_drag_per_s_ = 0.0;
  bool velocities_are_current_ = false;
  Mould mould_;
  double skin_m_;
  double law_scale_ = 1.0;
  TangentialLaw tangential_;
  TangentialLaw wall_tangential_;
  const FailureLaw* failure_ = nullptr;
  const Weakening* weakening_ = nullptr;
  std::vector<double> later_quantiles_;      // the strength quantiles of second and later fractures
  std::vector<std::uint8_t> broke_this_step_;

  // Candidate pairs as structure-of-arrays (STYLE.md), sorted by (i, j). A settled specimen has
  // about 15 candidates for each pair in touch: the scan over all of them reads 9 bytes of an open
  // one, where a whole record (136 bytes) would stream megabytes a step through the cache.
  std::vector<std::uint32_t> pair_i_, pair_j_;
  std::vector<std::uint8_t> pair_flags_;
  std::vector<PairContact> pairs_;
  // Kept apart from the records: the consolidation gathers these for every particle, every step,
  // and a compact array keeps that gather in cache.
  std::vector<Eigen::Vector3d> pair_force_on_i_;
  std::array<std::vector<double>, wall_count> wall_normal_force_;  // per particle, for the sums
  std::vector<std::uint32_t> incidence_start_;   // CSR: pairs touching each particle
  std::vector<std::int32_t> incidence_;          // pair index + 1, negated when the particle is j
  std::vector<NormalLaw> wall_laws_;
  std::vector<double> wall_radius_factor_;
  std::array<std::vector<WallContact>, wall_count> walls_;
  // Per wall and particle: the record holds something to clear. Most particles touch no wall, and
  // this byte spares reading their record every step.
  std::array<std::vector<std::uint8_t>, wall_count> wall_has_history_;
  // The Hertz-Mindlin model's laws and pair shear displacements, beside the records above (empty
  // for the paper's law, so its pair records stay as small as they are): pairs aligned with pairs_,
  // walls per particle (one law for the three walls: they are of one material).
  struct HertzPair {
    HertzMindlinLaw law;
    Eigen::Vector3d shear_m = Eigen::Vector3d::Zero();
  };
  std::vector<HertzPair> hertz_pairs_;
  std::vector<HertzMindlinLaw> hertz_wall_laws_;
  std::vector<double> x_at_build_, y_at_build_, z_at_build_;

  WallForces wall_forces_;
  bool fracture_candidates_ = false;
  std::vector<FractureEvent> fractures_;
  double time_s_ = 0.0;
  std::uint64_t steps_ = 0;
  std::uint64_t rebuilds_ = 0;
};

}  // namespace ugm
