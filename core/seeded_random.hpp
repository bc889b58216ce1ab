#pragma once
// The one random engine of the project: GSL's MT19937 (gsl_rng_mt19937), whose output for a given
// seed is fixed by its published algorithm and does not depend on the compiler's <random>
// distributions, so a seed means the same specimen on every machine.

#include <gsl/gsl_rng.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace ugm {

class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed);
  SeededRandom(SeededRandom&&) noexcept;
  SeededRandom& operator=(SeededRandom&&) noexcept;
  ~SeededRandom();

  std::uint64_t seed() const { return seed_; }
  double uniform_open();                         // (0, 1), gsl_rng_uniform_pos
  double gaussian(double sigma);                 // N(0, sigma^2), gsl_ran_gaussian
  void shuffle(std::vector<double>& values);     // gsl_ran_shuffle

 private:
  struct Free {
    void operator()(gsl_rng* rng) const;
  };
  std::uint64_t seed_;
  std::unique_ptr<gsl_rng, Free> rng_;
};

}  // namespace ugm
