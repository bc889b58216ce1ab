#pragma once
// Where the volume of a fractured particle goes on the sieves (MODEL.md §9), and the sieve analysis
// after a test. The fragments are bookkeeping only: the DEM particle keeps its size (§6).

#include <memory>
#include <string>
#include <vector>

#include "core/parameter_set.hpp"
#include "core/sieve_analysis.hpp"

namespace ugm {

class FragmentModel {
 public:
  virtual ~FragmentModel() = default;
  virtual std::string name() const = 0;
  virtual ParameterSet parameters() const = 0;
  // Adds the volume of one fractured sphere to `analysis`, spread over the size classes.
  virtual void add_fragments(const SieveSet& sieves, double diameter_m,
                             SieveAnalysis& analysis) const = 0;
};

// The base model: the whole volume moves to the next smaller sieve (a particle retained on 8 mm
// breaks into 4-8 mm fragments); what was on the finest sieve goes to the pan, and the pan stays.
class NextSmallerSieveFragments final : public FragmentModel {
 public:
  static constexpr const char* registry_name = "next-smaller-sieve";
  std::string name() const override { return registry_name; }
  ParameterSet parameters() const override { return {}; }
  void add_fragments(const SieveSet& sieves, double diameter_m, SieveAnalysis& analysis) const override;
};

// Sieve analysis after a test: intact spheres by their size, fractured ones by the fragment model.
SieveAnalysis sieve_after_fracture(const SieveSet& sieves, const std::vector<double>& diameters_m,
                                   const std::vector<bool>& fractured, const FragmentModel& fragments);

}  // namespace ugm
