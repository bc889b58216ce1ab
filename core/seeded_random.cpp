#include "core/seeded_random.hpp"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <stdexcept>

namespace ugm {

void SeededRandom::Free::operator()(gsl_rng* rng) const { gsl_rng_free(rng); }

SeededRandom::SeededRandom(std::uint64_t seed) : seed_(seed), rng_(gsl_rng_alloc(gsl_rng_mt19937)) {
  if (!rng_) throw std::runtime_error("SeededRandom: gsl_rng_alloc failed");
  // gsl_rng_set takes an unsigned long (64 bits on every platform we build for).
  gsl_rng_set(rng_.get(), static_cast<unsigned long>(seed));
}

SeededRandom::SeededRandom(SeededRandom&&) noexcept = default;
SeededRandom& SeededRandom::operator=(SeededRandom&&) noexcept = default;
SeededRandom::~SeededRandom() = default;

double SeededRandom::uniform_open() { return gsl_rng_uniform_pos(rng_.get()); }

double SeededRandom::gaussian(double sigma) { return gsl_ran_gaussian(rng_.get(), sigma); }

void SeededRandom::shuffle(std::vector<double>& values) {
  gsl_ran_shuffle(rng_.get(), values.data(), values.size(), sizeof(double));
}

}  // namespace ugm
