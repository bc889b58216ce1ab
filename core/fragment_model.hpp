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
  // Adds the volume of a sphere that fractured in size class `parent_class` to `analysis`, spread
  // over the classes below it.
  virtual void add_fragments(const SieveSet& sieves, std::size_t parent_class, double volume_m3, SieveAnalysis& analysis) const = 0;
};

// The base model: the whole volume moves to the next smaller sieve (a particle retained on 8 mm
// breaks into 4-8 mm fragments); what was on the finest sieve goes to the pan, and the pan stays.
class NextSmallerSieveFragments final : public FragmentModel {
 public:
  static constexpr const char* registry_name = "next-smaller-sieve";
  std::string name() const override { return registry_name; }
  ParameterSet parameters() const override { return {}; }
  void add_fragments(const SieveSet& sieves, std::size_t parent_class, double volume_m3, SieveAnalysis& analysis) const override;
};

// Sieve analysis after a test: intact spheres by their size, fractured ones by the fragment model.
// A sphere fractured k times fractures, for the sieves, from k - 1 classes below its own (its
// earlier fragments' class); one that would start below the finest sieve is all in the pan.
SieveAnalysis sieve_after_fracture(const SieveSet& sieves, const std::vector<double>& diameters_m,
                                   const std::vector<int>& fracture_counts, const FragmentModel& fragments);
SieveAnalysis sieve_after_fracture(const SieveSet& sieves, const std::vector<double>& diameters_m,
                                   const std::vector<bool>& fractured, const FragmentModel& fragments);

}  // namespace ugm
