#pragma once
// Normal contact law of MODEL.md §3 (the paper's eqs. 3-11): a linear asperity regime, a Hertzian
// regime and a linear plastic regime on loading; a Hertzian branch through the largest overlap
// reached on unloading and reloading.

namespace ugm {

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

}  // namespace ugm
