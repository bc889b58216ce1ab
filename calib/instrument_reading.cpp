#include "calib/instrument_reading.hpp"

#include "core/model_registry.hpp"

namespace ugm {

Experiment as_read_by(const Experiment& recorded, const ModelParameters& parameters) {
  const ModelRegistry& registry = builtin_model_registry();
  if (parameters.instrument == registry.base_variant(ModelRole::instrument)) return recorded;
  const auto instrument = registry.make_instrument(parameters.instrument, parameters.values_of(ModelRole::instrument));
  Experiment read = recorded;
  for (Repetition& r : read.repetitions)
    for (std::size_t k = 0; k < r.compression_m.size(); ++k) r.compression_m[k] = instrument->corrected_m(r.compression_m[k], r.force_N[k]);
  return read;
}

}  // namespace ugm
