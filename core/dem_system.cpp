#include "core/dem_system.hpp"

#include <omp.h>

#include <algorithm>
#include <numeric>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/contact_pair.hpp"

namespace ugm {

namespace {

NormalLawConstants scaled(const NormalLawConstants& c, double scale) {
  NormalLawConstants s = c;
  s.asperity_force_N *= scale;
  return s;
}

double sign(double v) { return (v > 0.0) - (v < 0.0); }

}  // namespace

// An open wall contact loses its history (MODEL.md §3), and its force leaves the wall's sums. The
// caller calls only where the flag says there is something to clear: most particles touch no wall
// in most steps, and the step's particle loop then reads one byte per wall.
void DemSystem::clear_wall_contact(int wall, std::uint32_t i) {
  walls_[wall][i] = WallContact{};
  wall_has_history_[wall][i] = 0;
  wall_normal_force_[wall][i] = 0.0;
}

DemSystem::DemSystem(Particles particles, const MaterialParameters& material, const Mould& mould, double skin_m)
    : original_index_(spatial_order(particles)),
      material_(material),
      thread_tuner_(omp_get_max_threads()),
      mould_(mould),
      skin_m_(skin_m),
      tangential_(material.poisson_ratio, material.friction),
      wall_tangential_(material.poisson_ratio, material.wall_friction) {
  if (!(skin_m > 0.0)) throw std::invalid_argument("DemSystem: Verlet skin must be positive");
  particles_ = gathered(particles, original_index_);
  const std::size_t n = particles_.size();
  engine_index_.assign(n, 0);
  for (std::uint32_t k = 0; k < n; ++k) engine_index_[original_index_[k]] = k;
  inverse_mass_.resize(n);
  for (std::size_t i = 0; i < n; ++i) inverse_mass_[i] = 1.0 / particles_.mass[i];
  for (auto& wall : walls_) wall.assign(n, WallContact{});
  for (auto& flags : wall_has_history_) flags.assign(n, 0);
  wall_radius_factor_.assign(n, 0.0);
  for (std::uint32_t i = 0; i < n; ++i) wall_laws_.push_back(wall_law(i));
  if (hertz_mindlin()) restitution_beta(material_.restitution);  // throws on an e outside (0, 1] before any step
  refresh_hertz_laws();
  rebuild_neighbours();
}

HertzMindlinLaw DemSystem::hertz_pair_law(std::uint32_t i, std::uint32_t j) const {
  const ElasticSolid a{law_scale_ * particles_.youngs_modulus[i], material_.poisson_ratio};
  const ElasticSolid b{law_scale_ * particles_.youngs_modulus[j], material_.poisson_ratio};
  const double mi = particles_.mass[i], mj = particles_.mass[j];
  return HertzMindlinLaw(effective_radius(particles_.radius[i], particles_.radius[j]), effective_modulus(a, b),
                         effective_shear_modulus(a, b), mi * mj / (mi + mj), material_.restitution, material_.friction);
}

HertzMindlinLaw DemSystem::hertz_wall_law(std::uint32_t i) const {
  const ElasticSolid particle{law_scale_ * particles_.youngs_modulus[i], material_.poisson_ratio};
  const ElasticSolid wall{law_scale_ * material_.walls.youngs_modulus_Pa, material_.walls.poisson_ratio};
  return HertzMindlinLaw(effective_radius_against_wall(particles_.radius[i]), effective_modulus(particle, wall),
                         effective_shear_modulus(particle, wall), particles_.mass[i], material_.restitution,
                         material_.wall_friction);
}

// The Hertz-Mindlin laws follow the moduli, the law scale and the friction; their shears are kept.
void DemSystem::refresh_hertz_laws() {
  if (!hertz_mindlin()) return;
  hertz_wall_laws_.clear();
  for (std::uint32_t i = 0; i < particles_.size(); ++i) hertz_wall_laws_.push_back(hertz_wall_law(i));
  for (std::size_t k = 0; k < hertz_pairs_.size(); ++k) hertz_pairs_[k].law = hertz_pair_law(pair_i_[k], pair_j_[k]);
}

NormalLaw DemSystem::pair_law(std::uint32_t i, std::uint32_t j) const {
  const double e_eff = effective_modulus({particles_.youngs_modulus[i], material_.poisson_ratio},
                                         {particles_.youngs_modulus[j], material_.poisson_ratio});
  return NormalLaw(effective_radius(particles_.radius[i], particles_.radius[j]), law_scale_ * e_eff,
                   scaled(material_.normal_constants, law_scale_));
}

NormalLaw DemSystem::wall_law(std::uint32_t i) const {
  const double e_eff = effective_modulus_against_wall({particles_.youngs_modulus[i], material_.poisson_ratio});
  return NormalLaw(effective_radius_against_wall(particles_.radius[i]), law_scale_ * e_eff,
                   scaled(material_.normal_constants, law_scale_));
}

void DemSystem::enable_failure(const FailureLaw& failure, const Weakening& weakening,
                               const std::vector<double>& quantiles) {
  const std::size_t n = particles_.size();
  const std::size_t per_particle = static_cast<std::size_t>(std::max(1, weakening.max_fractures()));
  if (quantiles.size() != n * per_particle)
    throw std::invalid_argument("enable_failure: " + std::to_string(quantiles.size()) + " quantiles for " + std::to_string(n) +
                                " particles that may fracture " + std::to_string(per_particle) + " times each");
  failure_ = &failure;
  weakening_ = &weakening;
  later_quantiles_.assign(quantiles.begin() + static_cast<std::ptrdiff_t>(n), quantiles.end());
  broke_this_step_.assign(n, 0);
  caller_view_current_ = false;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    particles_.strength_factor[i] = failure.strength_factor(quantiles[original_index_[i]]);
    particles_.may_fracture[i] = 1;
    wall_radius_factor_[i] = failure.radius_factor(effective_radius_against_wall(particles_.radius[i]));
  }
  for (auto& pair : pairs_) pair.radius_factor = failure.radius_factor(pair.law.effective_radius_m());
}

void DemSystem::set_law_scale(double scale) {
  if (!(scale > 0.0 && scale <= 1.0)) throw std::invalid_argument("set_law_scale: scale must lie in (0, 1]");
  law_scale_ = scale;
  for (std::size_t k = 0; k < pairs_.size(); ++k) pairs_[k].law = pair_law(pair_i_[k], pair_j_[k]);
  for (std::uint32_t i = 0; i < particles_.size(); ++i) wall_laws_[i] = wall_law(i);
  refresh_hertz_laws();
  forget_contact_histories();
}

void DemSystem::forget_contact_histories() {
  for (auto& pair : pairs_) {
    pair.normal = NormalHistory{};
    pair.tangential_N.setZero();
    pair.tangential_stiffness = 0.0;
  }
  for (auto& wall : walls_)
    for (auto& contact : wall) contact = WallContact{};
  for (auto& flags : wall_has_history_) std::fill(flags.begin(), flags.end(), 0);
  // A wall force is non-zero only where its flag is set (the particle loop clears by the flag).
  for (auto& forces : wall_normal_force_) std::fill(forces.begin(), forces.end(), 0.0);
  for (auto& pair : hertz_pairs_) pair.shear_m.setZero();
}

void DemSystem::set_friction(double particle_friction, double wall_friction) {
  material_.friction = particle_friction;
  material_.wall_friction = wall_friction;
  tangential_ = TangentialLaw(material_.poisson_ratio, particle_friction);
  wall_tangential_ = TangentialLaw(material_.poisson_ratio, wall_friction);
  refresh_hertz_laws();
}

void DemSystem::set_skin(double skin_m) {
  if (!(skin_m > 0.0)) throw std::invalid_argument("DemSystem: Verlet skin must be positive");
  skin_m_ = skin_m;
  rebuild_neighbours();
}

void DemSystem::rebuild_neighbours() {
  std::vector<CandidatePair> candidates = find_candidate_pairs(particles_, skin_m_);
  // Each pair keeps the orientation the caller's order gives it (i the lower caller index), so its
  // arithmetic (j to i, i minus j) is the same whatever the engine's order.
  for (CandidatePair& c : candidates)
    if (original_index_[c.i] > original_index_[c.j]) std::swap(c.i, c.j);
  std::sort(candidates.begin(), candidates.end(),
            [](const CandidatePair& a, const CandidatePair& b) { return a.i < b.i || (a.i == b.i && a.j < b.j); });
  if (candidates.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::length_error("DemSystem: " + std::to_string(candidates.size()) + " candidate pairs, more than the incidence index holds");
  std::vector<PairContact> rebuilt;
  std::vector<HertzPair> rebuilt_hertz;
  std::vector<std::uint32_t> rebuilt_i, rebuilt_j;
  std::vector<std::uint8_t> rebuilt_flags;
  rebuilt.reserve(candidates.size());
  rebuilt_i.reserve(candidates.size()), rebuilt_j.reserve(candidates.size()), rebuilt_flags.reserve(candidates.size());
  // Both lists are sorted by (i, j): a merge keeps every surviving contact's history.
  std::size_t old = 0;
  for (const CandidatePair& c : candidates) {
    while (old < pairs_.size() && (pair_i_[old] < c.i || (pair_i_[old] == c.i && pair_j_[old] < c.j))) ++old;
    if (old < pairs_.size() && pair_i_[old] == c.i && pair_j_[old] == c.j) {
      rebuilt.push_back(pairs_[old]);
      rebuilt_flags.push_back(pair_flags_[old]);
      if (hertz_mindlin()) rebuilt_hertz.push_back(hertz_pairs_[old]);
    } else {
      NormalLaw law = pair_law(c.i, c.j);
      const double radius_factor = failure_ ? failure_->radius_factor(law.effective_radius_m()) : 0.0;
      rebuilt.push_back(PairContact{law, radius_factor});
      rebuilt_flags.push_back(0);
      if (hertz_mindlin()) rebuilt_hertz.push_back(HertzPair{hertz_pair_law(c.i, c.j)});
    }
    rebuilt_i.push_back(c.i), rebuilt_j.push_back(c.j);
  }
  pairs_ = std::move(rebuilt);
  hertz_pairs_ = std::move(rebuilt_hertz);
  pair_i_ = std::move(rebuilt_i), pair_j_ = std::move(rebuilt_j), pair_flags_ = std::move(rebuilt_flags);
  pair_force_on_i_.assign(pairs_.size(), Eigen::Vector3d::Zero());

  const std::size_t n = particles_.size();
  for (auto& forces : wall_normal_force_) forces.assign(n, 0.0);
  incidence_start_.assign(n + 1, 0);
  for (std::size_t k = 0; k < pairs_.size(); ++k) ++incidence_start_[pair_i_[k] + 1], ++incidence_start_[pair_j_[k] + 1];
  for (std::size_t i = 0; i < n; ++i) incidence_start_[i + 1] += incidence_start_[i];
  incidence_.assign(incidence_start_[n], 0);
  // Each particle's pairs in the caller's pair order: its forces are summed in that order.
  pairs_in_caller_order_.resize(pairs_.size());
  std::iota(pairs_in_caller_order_.begin(), pairs_in_caller_order_.end(), 0u);
  std::sort(pairs_in_caller_order_.begin(), pairs_in_caller_order_.end(), [&](std::uint32_t a, std::uint32_t b) {
    const std::uint32_t ai = original_index_[pair_i_[a]], bi = original_index_[pair_i_[b]];
    return ai < bi || (ai == bi && original_index_[pair_j_[a]] < original_index_[pair_j_[b]]);
  });
  std::vector<std::uint32_t> fill(incidence_start_.begin(), incidence_start_.end() - 1);
  for (const std::uint32_t k : pairs_in_caller_order_) {
    incidence_[fill[pair_i_[k]]++] = static_cast<std::int32_t>(k) + 1;
    incidence_[fill[pair_j_[k]]++] = -(static_cast<std::int32_t>(k) + 1);
  }
  x_at_build_ = particles_.x;
  y_at_build_ = particles_.y;
  z_at_build_ = particles_.z;
  ++rebuilds_;
}

inline double DemSystem::wall_overlap(std::uint32_t i, int wall) const {
  const Particles& p = particles_;
  const double r = p.radius[i];
  if (wall == 0) return r - p.z[i];
  if (wall == 1) {
    const double rho_sq = p.x[i] * p.x[i] + p.y[i] * p.y[i];
    const double clear = mould_.inner_radius_m - r;
    if (clear > 0.0 && rho_sq < clear * clear) return -1.0;  // the usual case: nowhere near the mould
    return std::sqrt(rho_sq) + r - mould_.inner_radius_m;
  }
  return mould_.head_present ? p.z[i] + r - mould_.head_z_m : -1.0;
}

template <bool hertz>
DemSystem::WallTouch DemSystem::wall_contact(std::uint32_t i, int wall, double overlap, double dt_s) {
  const Particles& p = particles_;
  Eigen::Vector3d normal;  // from the wall into the particle
  Eigen::Vector3d wall_velocity = Eigen::Vector3d::Zero();
  if (wall == 0) {
    normal = Eigen::Vector3d(0, 0, 1);
  } else if (wall == 1) {
    const double rho = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i]);
    normal = rho > 0.0 ? Eigen::Vector3d(-p.x[i] / rho, -p.y[i] / rho, 0.0) : Eigen::Vector3d(1, 0, 0);
  } else {
    normal = Eigen::Vector3d(0, 0, -1);
    wall_velocity.z() = mould_.head_velocity_m_per_s;
  }
  WallContact& contact = walls_[wall][i];
  wall_has_history_[wall][i] = 1;
  if constexpr (hertz) {
    const Eigen::Vector3d relative_velocity = Eigen::Vector3d(p.vx[i], p.vy[i], p.vz[i]) - wall_velocity;
    const HertzMindlinResponse h = hertz_wall_laws_[i].evaluate(overlap, normal, relative_velocity, dt_s, contact.shear_m);
    contact.shear_m = h.shear_m;
    contact.normal.max_overlap_m = std::max(contact.normal.max_overlap_m, overlap);
    contact.normal_force_N = h.normal_force_N;
    contact.breaks = p.may_fracture[i] && failure_ &&
                     reaches_critical_force(h.normal_force_N, p.strength_factor[i], wall_radius_factor_[i], law_scale_);
    return {h.normal_force_N * normal + h.tangential_force_N, h.normal_force_N, contact.breaks};
  }
  const NormalLaw& law = wall_laws_[i];
  const NormalResponse n = law.evaluate(overlap, contact.normal);
  contact.normal = n.history;
  contact.normal_force_N = n.force_N;
  const Eigen::Vector3d relative_velocity = Eigen::Vector3d(p.vx[i], p.vy[i], p.vz[i]) - wall_velocity;
  const TangentialResponse t =
      wall_tangential_.update_from_base({contact.tangential_N, contact.tangential_stiffness}, normal,
                                        relative_velocity * dt_s, n.mindlin_base, n.force_N);
  contact.tangential_N = t.history.force_N;
  contact.tangential_stiffness = t.history.stiffness_N_per_m;
  contact.breaks = p.may_fracture[i] && failure_ &&
                   reaches_critical_force(n.force_N, p.strength_factor[i], wall_radius_factor_[i], law_scale_);
  return {n.force_N * normal + contact.tangential_N, n.force_N, contact.breaks};
}

template <bool hertz>
int DemSystem::pair_forces(double dt_s) {
  const Particles& p = particles_;
  const long pair_count = static_cast<long>(pairs_.size());
  const auto either = [](int a, int b) { return a | b; };
  return pair_loop_.run(step_threads_, pair_count, 0, either, [&](long first, long last) {
    // The scan reads the arrays through pointers taken once: the loop stores bytes (the flags),
    // which may alias anything, so through the vectors the compiler fetched every array's address
    // again for each candidate.
    const double* const x = p.x.data();
    const double* const y = p.y.data();
    const double* const z = p.z.data();
    const double* const radius = p.radius.data();
    const std::uint32_t* const first_of_pair = pair_i_.data();
    const std::uint32_t* const second_of_pair = pair_j_.data();
    std::uint8_t* const flags_of_pair = pair_flags_.data();
    int any_break = 0;
    for (long k = first; k < last; ++k) {
      const std::size_t pk = static_cast<std::size_t>(k);
      const std::uint32_t i = first_of_pair[pk], j = second_of_pair[pk];
      const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
      const double distance_sq = dx * dx + dy * dy + dz * dz;
      const double reach = radius[i] + radius[j];
      if (distance_sq >= reach * reach) {
        // Open: deleted with its history (MODEL.md §3); the record stays as a candidate. The
        // Hertz-Mindlin shear is not cleared: LIGGGHTS 3.8 clears a pair's history only in
        // surfacesClose, which its pair loop calls only inside contact_distance_factor (default 1,
        // so never), and fix contacthistory carries a pair's history across neighbour rebuilds
        // while the pair stays a neighbour. A pair that parts and touches again within the skin so
        // resumes with its old shear; found by tracing the D packing (step 29, README).
        if (flags_of_pair[pk] != 0) {
          PairContact& c = pairs_[pk];
          c.normal = NormalHistory{};
          c.tangential_N.setZero();
          c.tangential_stiffness = 0.0;
          c.normal_force_N = 0.0;
          pair_force_on_i_[pk].setZero();
          flags_of_pair[pk] = 0;
        }
        continue;
      }
      PairContact& c = pairs_[pk];
      const double distance = std::sqrt(distance_sq);
      const Eigen::Vector3d normal(dx / distance, dy / distance, dz / distance);  // from j to i
      double normal_force;
      if constexpr (hertz) {
        const Eigen::Vector3d relative_velocity(p.vx[i] - p.vx[j], p.vy[i] - p.vy[j], p.vz[i] - p.vz[j]);
        HertzPair& h = hertz_pairs_[pk];
        const HertzMindlinResponse hr = h.law.evaluate(reach - distance, normal, relative_velocity, dt_s, h.shear_m);
        h.shear_m = hr.shear_m;
        c.normal.max_overlap_m = std::max(c.normal.max_overlap_m, reach - distance);
        c.normal_force_N = normal_force = hr.normal_force_N;
        pair_force_on_i_[pk] = hr.normal_force_N * normal + hr.tangential_force_N;
      } else {
        const NormalResponse nr = c.law.evaluate(reach - distance, c.normal);
        c.normal = nr.history;
        c.normal_force_N = normal_force = nr.force_N;
        const Eigen::Vector3d relative_velocity(p.vx[i] - p.vx[j], p.vy[i] - p.vy[j], p.vz[i] - p.vz[j]);
        const TangentialResponse tr = tangential_.update_from_base({c.tangential_N, c.tangential_stiffness}, normal,
                                                                   relative_velocity * dt_s, nr.mindlin_base, nr.force_N);
        c.tangential_N = tr.history.force_N;
        c.tangential_stiffness = tr.history.stiffness_N_per_m;
        pair_force_on_i_[pk] = nr.force_N * normal + c.tangential_N;
      }
      std::uint8_t flags = pair_has_history;
      if (failure_) {
        // F_C of each particle at this contact's R0 (eq. 15).
        const bool breaks_i = p.may_fracture[i] && reaches_critical_force(normal_force, p.strength_factor[i], c.radius_factor, law_scale_);
        const bool breaks_j = p.may_fracture[j] && reaches_critical_force(normal_force, p.strength_factor[j], c.radius_factor, law_scale_);
        flags |= (breaks_i ? pair_breaks_i : 0) | (breaks_j ? pair_breaks_j : 0);
        any_break |= breaks_i | breaks_j;
      }
      flags_of_pair[pk] = flags;
    }
    return any_break;
  });
}

void DemSystem::compute_forces(double dt_s) {
  if (hertz_mindlin())
    compute_forces_of<true>(dt_s);
  else
    compute_forces_of<false>(dt_s);
}

template <bool hertz>
void DemSystem::compute_forces_of(double dt_s) {
  Particles& p = particles_;
  const std::size_t n = p.size();
  const int pair_breaks = pair_forces<hertz>(dt_s);

  const double g = material_.gravity_m_per_s2;
  const auto either = [](int a, int b) { return a | b; };
  const int wall_breaks = particle_loop_.run(step_threads_, static_cast<long>(n), 0, either, [&](long first, long last) {
    // Pointers taken once, as in the pair loop: the calls below for wall contacts would otherwise
    // make the compiler fetch each array's address again.
    const std::uint32_t* const incidence_start = incidence_start_.data();
    const std::int32_t* const incidence = incidence_.data();
    const Eigen::Vector3d* const pair_force_on_i = pair_force_on_i_.data();
    const double* const mass = p.mass.data();
    const double gravity = g, spring_dt_s = dt_s;  // copies: see the move loop (step)
    int any_break = 0;
    for (long li = first; li < last; ++li) {
      const std::uint32_t i = static_cast<std::uint32_t>(li);
      Eigen::Vector3d force(0.0, 0.0, -mass[i] * gravity);
      // Without a branch on the sign: a particle's entries run j-roles then i-roles in counts that
      // vary from particle to particle, and the branch mispredicted about once a particle. Adding
      // (-1) f is subtracting f, bit for bit.
      for (std::uint32_t k = incidence_start[i]; k < incidence_start[i + 1]; ++k) {
        const std::int32_t e = incidence[k];
        const std::int32_t negative = e >> 31;  // -1 where the particle is the pair's j, else 0
        const std::size_t pair = static_cast<std::size_t>((e ^ negative) - negative - 1);
        force += static_cast<double>(negative | 1) * pair_force_on_i[pair];
      }
      for (int wall = 0; wall < wall_count; ++wall) {
        const double overlap = wall_overlap(i, wall);
        if (overlap <= 0.0) {
          if (wall_has_history_[wall][i]) clear_wall_contact(wall, i);
          continue;
        }
        const WallTouch touch = wall_contact<hertz>(i, wall, overlap, spring_dt_s);
        force += touch.force_N;
        any_break |= touch.breaks;
        wall_normal_force_[wall][i] = touch.normal_force_N;
      }
      p.fx[i] = force.x(), p.fy[i] = force.y(), p.fz[i] = force.z();
    }
    return any_break;
  });
  fracture_candidates_ = (pair_breaks | wall_breaks) != 0;

  // Observables in particle order: the same sum whatever the thread count.
  WallForces sums;
  for (const std::uint32_t i : engine_index_) {
    sums.plate_N += wall_normal_force_[0][i];
    sums.cylinder_radial_N += wall_normal_force_[1][i];
    sums.head_N += wall_normal_force_[2][i];
    sums.head_contacts += wall_normal_force_[2][i] > 0.0;
  }
  wall_forces_ = sums;
}

void DemSystem::refresh_laws_of(std::uint32_t particle) {
  for (std::uint32_t k = incidence_start_[particle]; k < incidence_start_[particle + 1]; ++k) {
    const std::size_t pk = static_cast<std::size_t>(std::abs(incidence_[k]) - 1);
    pairs_[pk].law = pair_law(pair_i_[pk], pair_j_[pk]);
    if (hertz_mindlin()) hertz_pairs_[pk].law = hertz_pair_law(pair_i_[pk], pair_j_[pk]);
  }
  wall_laws_[particle] = wall_law(particle);
  if (hertz_mindlin()) hertz_wall_laws_[particle] = hertz_wall_law(particle);
}

void DemSystem::apply_fractures() {
  // The scan below reads every contact record; a step without a candidate skips it.
  if (!failure_ || !fracture_candidates_) return;
  Particles& p = particles_;
  std::vector<std::uint32_t> changed;
  auto fracture = [&](std::uint32_t i, ContactKind kind, std::uint32_t partner, double force, double critical) {
    if (!p.may_fracture[i] || broke_this_step_[i]) return;  // once per step, whatever the contacts
    broke_this_step_[i] = 1;
    p.fracture_count[i] += 1;
    p.fractured[i] = 1;
    const WeakeningOutcome outcome = weakening_->after_fracture(
        {p.initial_modulus[i], p.youngs_modulus[i], p.fracture_count[i], 2.0 * p.radius[i]});
    p.youngs_modulus[i] = outcome.modulus_Pa;
    p.may_fracture[i] = outcome.may_fracture_again;
    if (outcome.may_fracture_again) {
      // A fresh strength for the fragment, its quantile the next of its own, for its smaller size.
      const std::size_t later = static_cast<std::size_t>(p.fracture_count[i] - 1) * p.size() + original_index_[i];
      p.strength_factor[i] = failure_->strength_factor(later_quantiles_.at(later)) * failure_->strength_scale_for_size(outcome.fragment_size_ratio);
    }
    fractures_.push_back({original_index_[i], time_s_, mould_.head_z_m, p.x[i], p.y[i], p.z[i], 2.0 * p.radius[i], kind,
                          original_index_[partner], force, critical});
    changed.push_back(i);
  };
  // Fixed order: pairs by (i, j), then walls by particle, in the caller's order.
  for (const std::uint32_t k : pairs_in_caller_order_) {
    if (!(pair_flags_[k] & (pair_breaks_i | pair_breaks_j))) continue;
    const PairContact& c = pairs_[k];
    const std::uint32_t i = pair_i_[k], j = pair_j_[k];
    if (pair_flags_[k] & pair_breaks_i) fracture(i, ContactKind::particle, j, c.normal_force_N, critical_force_N(p.strength_factor[i], c.radius_factor));
    if (pair_flags_[k] & pair_breaks_j) fracture(j, ContactKind::particle, i, c.normal_force_N, critical_force_N(p.strength_factor[j], c.radius_factor));
  }
  const ContactKind kinds[wall_count] = {ContactKind::plate, ContactKind::cylinder, ContactKind::head};
  for (int wall = 0; wall < wall_count; ++wall)
    for (const std::uint32_t i : engine_index_)
      if (walls_[wall][i].breaks)
        fracture(i, kinds[wall], i, walls_[wall][i].normal_force_N, critical_force_N(p.strength_factor[i], wall_radius_factor_[i]));
  // The weakened modulus acts from the next force evaluation on (MODEL.md §6).
  for (std::uint32_t i : changed) {
    refresh_laws_of(i);
    broke_this_step_[i] = 0;
  }
}

void DemSystem::set_threads(int threads, bool adaptive) {
  if (threads < 1) throw std::invalid_argument("DemSystem: " + std::to_string(threads) + " threads; at least 1 expected");
  thread_tuner_ = ThreadTuner(threads);
  adaptive_threads_ = adaptive;
}

void DemSystem::step(double dt_s) {
  // Only a tuner with a choice reads the clock: a run of one thread (each seed of a study) has none.
  const bool tuning = adaptive_threads_ && thread_tuner_.team() > 1;
  const auto started = tuning ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  step_threads_ = tuning ? thread_tuner_.threads_for_next_step() : thread_tuner_.team();
  const bool velocities_are_current = velocities_are_current_;
  velocities_are_current_ = false;
  compute_forces(velocities_are_current ? 0.0 : dt_s);  // the springs' increment: v dt, none from current velocities
  apply_fractures();
  Particles& p = particles_;
  const double zeta = material_.local_damping;
  const long n = static_cast<long>(p.size());
  // The drag's exact decay over one step; without drag the velocities are not touched.
  const double kept = settling_drag_per_s_ > 0.0 ? std::exp(-settling_drag_per_s_ * dt_s) : 1.0;
  const double kick_s = velocities_are_current ? 0.5 * dt_s : dt_s;
  const auto larger = [](double a, double b) { return std::max(a, b); };
  const double max_drift_sq = move_loop_.run(step_threads_, n, 0.0, larger, [&](long first, long last) {
    // Everything through locals: the loop stores doubles, which may alias the captured ones, so the
    // compiler read them again for each particle from the closure (on the master thread's stack).
    const double kick = kick_s, damping = zeta, decay = kept, step_s = dt_s;
    double* const vx = p.vx.data();
    double* const vy = p.vy.data();
    double* const vz = p.vz.data();
    double* const x = p.x.data();
    double* const y = p.y.data();
    double* const z = p.z.data();
    const double* const fx = p.fx.data();
    const double* const fy = p.fy.data();
    const double* const fz = p.fz.data();
    const double* const inverse_mass = inverse_mass_.data();
    const double* const x_at_build = x_at_build_.data();
    const double* const y_at_build = y_at_build_.data();
    const double* const z_at_build = z_at_build_.data();
    double largest_sq = 0.0;
    for (long li = first; li < last; ++li) {
      const std::size_t i = static_cast<std::size_t>(li);
      // eqs. 1-2: local damping opposes the velocity with a fraction of the unbalanced force.
      vx[i] += kick * (fx[i] - damping * std::abs(fx[i]) * sign(vx[i])) * inverse_mass[i];
      vy[i] += kick * (fy[i] - damping * std::abs(fy[i]) * sign(vy[i])) * inverse_mass[i];
      vz[i] += kick * (fz[i] - damping * std::abs(fz[i]) * sign(vz[i])) * inverse_mass[i];
      if (decay != 1.0) vx[i] *= decay, vy[i] *= decay, vz[i] *= decay;
      x[i] += step_s * vx[i];
      y[i] += step_s * vy[i];
      z[i] += step_s * vz[i];
      const double ddx = x[i] - x_at_build[i], ddy = y[i] - y_at_build[i], ddz = z[i] - z_at_build[i];
      largest_sq = std::max(largest_sq, ddx * ddx + ddy * ddy + ddz * ddz);
    }
    return largest_sq;
  });
  if (mould_.head_present) mould_.head_z_m += dt_s * mould_.head_velocity_m_per_s;
  time_s_ += dt_s;
  ++steps_;
  caller_view_current_ = false;
  // Two particles each moving half the skin can just have closed the gap the skin left.
  const bool rebuild = max_drift_sq > 0.25 * skin_m_ * skin_m_;
  if (rebuild) rebuild_neighbours();
  if (tuning) thread_tuner_.step_took(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), rebuild);
}

std::size_t DemSystem::contact_count() const {
  std::size_t count = 0;
  for (const auto& c : pairs_) count += c.normal_force_N > 0.0 || c.normal.max_overlap_m > 0.0;
  for (const auto& wall : walls_)
    for (const auto& c : wall) count += c.normal.max_overlap_m > 0.0;
  return count;
}

const Particles& DemSystem::particles() const {
  if (!caller_view_current_) {
    scatter_into(particles_, original_index_, caller_view_);
    caller_view_current_ = true;
  }
  return caller_view_;
}

double DemSystem::kinetic_energy_J() const {
  double e = 0.0;
  for (const std::uint32_t i : engine_index_)
    e += 0.5 * particles_.mass[i] *
         (particles_.vx[i] * particles_.vx[i] + particles_.vy[i] * particles_.vy[i] + particles_.vz[i] * particles_.vz[i]);
  return e;
}

double DemSystem::gravitational_energy_J() const {
  double e = 0.0;
  for (const std::uint32_t i : engine_index_) e += particles_.mass[i] * material_.gravity_m_per_s2 * particles_.z[i];
  return e;
}

double DemSystem::elastic_energy_J() const {
  const Particles& p = particles_;
  double e = 0.0;
  for (const std::uint32_t k : pairs_in_caller_order_) {
    const PairContact& c = pairs_[k];
    const std::uint32_t i = pair_i_[k], j = pair_j_[k];
    const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
    const double overlap = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
    if (hertz_mindlin()) {
      e += hertz_pairs_[k].law.elastic_energy_J(overlap, hertz_pairs_[k].shear_m);
      continue;
    }
    e += c.law.elastic_energy_J(overlap, c.normal);
    e += tangential_elastic_energy_J({c.tangential_N, c.tangential_stiffness});
  }
  for (const std::uint32_t i : engine_index_) {
    const double r = p.radius[i];
    const double overlaps[wall_count] = {r - p.z[i], std::hypot(p.x[i], p.y[i]) + r - mould_.inner_radius_m,
                                         mould_.head_present ? p.z[i] + r - mould_.head_z_m : -1.0};
    for (int wall = 0; wall < wall_count; ++wall) {
      const WallContact& c = walls_[wall][i];
      if (hertz_mindlin()) {
        e += hertz_wall_laws_[i].elastic_energy_J(overlaps[wall], c.shear_m);
        continue;
      }
      e += wall_laws_[i].elastic_energy_J(overlaps[wall], c.normal);
      e += tangential_elastic_energy_J({c.tangential_N, c.tangential_stiffness});
    }
  }
  return e;
}

std::vector<DemSystem::PairForce> DemSystem::pair_forces() const {
  std::vector<PairForce> out;
  for (const std::uint32_t k : pairs_in_caller_order_)
    if (pairs_[k].normal_force_N > 0.0) out.push_back({original_index_[pair_i_[k]], original_index_[pair_j_[k]], pairs_[k].normal_force_N});
  return out;
}

}  // namespace ugm
