#pragma once
// Sieve sets, the volume retained on each sieve, and the breakage index Bg of MODEL.md §9 (eq. 19).

#include <cstddef>
#include <vector>

namespace ugm {

// Sieve openings, strictly increasing. Size class 0 is the pan (finer than the finest sieve);
// class k >= 1 is the material retained on sieve k-1, i.e. opening[k-1] <= d < opening[k], and
// the last class is what stays on the coarsest sieve. A sphere is retained on the largest sieve
// whose opening does not exceed its diameter.
class SieveSet {
 public:
  explicit SieveSet(std::vector<double> openings_m);
  static SieveSet paper_default();  // 0.063 ... 22.4 mm (MODEL.md §9)

  const std::vector<double>& openings_m() const { return openings_m_; }
  std::size_t class_count() const { return openings_m_.size() + 1; }
  std::size_t size_class(double diameter_m) const;

 private:
  std::vector<double> openings_m_;
};

// Volume (equivalently mass, at one density) per size class.
struct SieveAnalysis {
  std::vector<double> class_volume_m3;
  double total() const;
  std::vector<double> retained_percent() const;  // per class, summing to 100
};

SieveAnalysis sieve_spheres(const SieveSet& sieves, const std::vector<double>& diameters_m);

// eq. 19: Bg = sum over classes of <dS_after - dS_before>, Macaulay brackets, in percent. The pan
// is a class like any other (fines produced by crushing count).
double breakage_index_percent(const std::vector<double>& retained_before_percent,
                              const std::vector<double>& retained_after_percent);

}  // namespace ugm
