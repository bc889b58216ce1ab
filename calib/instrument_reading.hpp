#pragma once
// The measured record as the model's instrument reads it (core/instrument.hpp): every repetition's
// curve with the instrument's error taken off. The base instrument (as recorded) leaves the
// experiment as loaded. Applied where measured data meet the model: the fit's targets, validation,
// the scatter study.

#include "io/experiment.hpp"
#include "core/model_parameters.hpp"

namespace ugm {

Experiment as_read_by(const Experiment& recorded, const ModelParameters& parameters);

}  // namespace ugm
