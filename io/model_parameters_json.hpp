#pragma once
// ModelParameters as JSON: the form the simulation key hashes, the run database stores
// (parameters_json), fit files and synthetic provenance carry.

#include <string>

#include <nlohmann/json.hpp>

#include "core/model_parameters.hpp"

namespace ugm {

// Canonical form: the base model's parameters in key order always (the keys of every recorded run
// depend on it), a variant's own parameters only where they differ from their defaults, then the
// variants (failure and instrument only when not the base one) and breakage only when false.
nlohmann::ordered_json parameters_json(const ModelParameters& parameters);

// The inverse; keys absent keep their defaults, unknown keys and wrong types are refused with a
// message naming `where`, the key and the value. Not validated: call validate().
ModelParameters parameters_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace ugm
