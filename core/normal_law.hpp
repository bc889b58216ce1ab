#pragma once
// Normal contact law of MODEL.md §3 (the paper's eqs. 3-11): a linear asperity regime, a Hertzian
// regime and a linear plastic regime on loading; a Hertzian branch through the largest overlap
// reached on unloading and reloading.

#include <cmath>

namespace ugm {

namespace normal_law_detail {
inline double pow_three_halves(double x) { return x * std::sqrt(x); }
inline double pow_two_thirds(double x) {
  const double c = std::cbrt(x);
  return c * c;
}
}  // namespace normal_law_detail

// The paper's constants, scaled with R0 as in eqs. 5 and 11. Named once here so no law carries
// a bare number.
struct NormalLawConstants {
  double asperity_overlap_m = 0.02e-3;                 // hs, eq. 4
  double asperity_force_N = 100.0;                     // Fs at R0 = reference radius, eq. 5
  double plastic_onset_overlap_m = 0.08e-3;            // hL - hs at R0 = reference radius, eq. 11
  double reference_radius_m = 6.25e-3;                 // the indenter radius the paper scales by
};

// The only history the law needs. F_max is not stored: it is F_N(h_max) on the loading curve and is
// derived when needed, so a contact whose modulus drops after fracture (MODEL.md §6) follows the
// new law at once, with no stale force to reconcile.
struct NormalHistory {
  double max_overlap_m = 0.0;  // h_max
  // h_p of h_max, kept from the first step off the loading curve (NAN: not yet) with the kp it was
  // derived under: a cache, not state. Why: h_p takes a cube root, and a contact off its loading
  // curve (most of them, by a hair, in a quasi-static test) took it every step: a quarter of a
  // step's time went to cbrt (perf, the wall-friction test, 2026-12-24). A changed law (the
  // modulus after fracture) has another kp and derives it anew; the value is the same expression
  // either way, so results are bit for bit those without the cache.
  double permanent_overlap_m = NAN;
  double permanent_for_kp = 0.0;
};

struct NormalResponse {
  double force_N;              // F_N >= 0, repulsive
  double stiffness_N_per_m;    // dF_N/dh on the branch in use (for the time step and diagnostics)
  NormalHistory history;       // history after this evaluation
  bool on_loading_curve;       // false on the unloading/reloading branch
  // kp^(2/3) F_N^(1/3), the factor of Mindlin's ks (eq. 13). On a Hertzian branch F = kp d^1.5, so
  // it is kp sqrt(d), which the stiffness already needs: the hot loop saves a cube root there.
  double mindlin_base;
};

class NormalLaw {
 public:
  NormalLaw(double effective_radius_m, double effective_modulus_Pa,
            const NormalLawConstants& constants = {});

  double effective_radius_m() const { return effective_radius_m_; }
  double kp() const { return kp_; }                               // eq. 8, N/m^1.5
  double kp_two_thirds() const { return kp_two_thirds_; }         // kp^(2/3), for Mindlin's ks
  double asperity_overlap_m() const { return asperity_overlap_m_; }    // hs
  double asperity_force_N() const { return asperity_force_N_; }        // Fs
  double hertz_offset_m() const { return hertz_offset_m_; }            // h1, eq. 7
  double plastic_overlap_m() const { return plastic_overlap_m_; }      // hL, eq. 11
  double plastic_onset_force_N() const { return plastic_onset_force_N_; }
  double plastic_slope_N_per_m() const { return plastic_slope_N_per_m_; }

  // F_N on first loading (eqs. 4, 6, 10).
  double loading_force(double overlap_m) const;
  // dF_N/dh on first loading. At hs the right-hand (Hertzian) slope is returned.
  double loading_stiffness(double overlap_m) const;

  // h_p = h_max - (F_max/kp)^(2/3); <= 0 means the contact is still reversible.
  double permanent_overlap(double max_overlap_m) const;

  // The force at overlap h given the history; returns the updated history. h <= 0 means the contact
  // opened: the engine deletes it with its history (MODEL.md §3).
  NormalResponse evaluate(double overlap_m, NormalHistory history) const;

  // Elastic energy the contact would give back if unloaded from h along its branch: (2/5) kp
  // (h - h_p)^2.5 on a Hertzian branch, (1/2)(Fs/hs) h^2 on the reversible asperity line.
  double elastic_energy_J(double overlap_m, NormalHistory history) const;

 private:
  double effective_radius_m_;
  double kp_;
  double kp_two_thirds_;
  double asperity_overlap_m_;
  double asperity_force_N_;
  double asperity_slope_N_per_m_;
  double hertz_offset_m_;
  double plastic_overlap_m_;
  double plastic_onset_force_N_;
  double plastic_slope_N_per_m_;
};

// The laws' step, here so the engine's pair loop inlines it: a call per contact and its returned
// record were a tenth of a step.
inline double NormalLaw::loading_force(double overlap_m) const {
  if (overlap_m <= 0.0) return 0.0;
  if (overlap_m <= asperity_overlap_m_) return asperity_slope_N_per_m_ * overlap_m;  // eq. 4
  if (overlap_m <= plastic_overlap_m_)
    return kp_ * normal_law_detail::pow_three_halves(overlap_m - hertz_offset_m_);  // eq. 6
  return plastic_onset_force_N_ + plastic_slope_N_per_m_ * (overlap_m - plastic_overlap_m_);  // eq. 10
}

inline double NormalLaw::loading_stiffness(double overlap_m) const {
  if (overlap_m <= 0.0) return 0.0;
  if (overlap_m < asperity_overlap_m_) return asperity_slope_N_per_m_;
  if (overlap_m <= plastic_overlap_m_) return 1.5 * kp_ * std::sqrt(overlap_m - hertz_offset_m_);
  return plastic_slope_N_per_m_;
}

inline double NormalLaw::permanent_overlap(double max_overlap_m) const {
  return max_overlap_m - normal_law_detail::pow_two_thirds(loading_force(max_overlap_m) / kp_);
}

inline NormalResponse NormalLaw::evaluate(double overlap_m, NormalHistory history) const {
  if (overlap_m <= 0.0) return {0.0, 0.0, NormalHistory{}, true, 0.0};
  auto off_hertz = [this](double force) { return kp_two_thirds_ * std::cbrt(force); };
  if (overlap_m >= history.max_overlap_m) {
    const NormalHistory reached{overlap_m};
    if (overlap_m <= asperity_overlap_m_) {
      const double force = asperity_slope_N_per_m_ * overlap_m;  // eq. 4
      return {force, asperity_slope_N_per_m_, reached, true, off_hertz(force)};
    }
    if (overlap_m <= plastic_overlap_m_) {
      const double depth = overlap_m - hertz_offset_m_;
      const double root = std::sqrt(depth);
      return {kp_ * depth * root, 1.5 * kp_ * root, reached, true, kp_ * root};  // eq. 6
    }
    const double force = plastic_onset_force_N_ + plastic_slope_N_per_m_ * (overlap_m - plastic_overlap_m_);  // eq. 10
    return {force, plastic_slope_N_per_m_, reached, true, off_hertz(force)};
  }
  if (!(history.permanent_for_kp == kp_)) {  // NAN or another law's: derive it
    history.permanent_overlap_m = permanent_overlap(history.max_overlap_m);
    history.permanent_for_kp = kp_;
  }
  const double permanent = history.permanent_overlap_m;
  if (permanent <= 0.0) {
    // Only inside the asperity regime: the contact is reversible and follows the loading line.
    const double force = loading_force(overlap_m);
    return {force, loading_stiffness(overlap_m), history, true, off_hertz(force)};
  }
  if (overlap_m <= permanent) return {0.0, 0.0, history, false, 0.0};
  const double depth = overlap_m - permanent;
  const double root = std::sqrt(depth);
  return {kp_ * depth * root, 1.5 * kp_ * root, history, false, kp_ * root};
}

}  // namespace ugm
