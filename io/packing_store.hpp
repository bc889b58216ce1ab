#pragma once
// Packings on disk and their cache. A packing file is CSV in SI units with the header
// `id,d_m,x_m,y_m,z_m` (the format of ../shared/peers/data/*_particles.csv, so the peers'
// packings load as they are), values written with 17 significant digits so they read back to the
// same doubles. Metadata (porosity, mu_dep, generator version, spec) sits beside it in JSON.
//
// The cache keys a packing by the SHA-256 of its spec (sizes, mass, mould, target porosity, packing
// seed, materials, generator version): a second run with the same key skips deposition. A fresh
// packing is written first and then read back, so a run from a fresh packing and one from the
// cache start from identical doubles.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/specimen.hpp"

namespace ugm {

void write_packing_csv(const std::filesystem::path& file, const Packing& packing);
// Reads positions and radii; errors name the file, line and value.
Packing read_packing_csv(const std::filesystem::path& file);

nlohmann::json specimen_spec_json(const SpecimenSpec& spec);
// The preparation as stored in packing keys and run records; absent in a record means legacy().
nlohmann::ordered_json preparation_json(const PreparationSpec& preparation);
// The inverse; refuses unknown keys and wrong types naming `where`. Validated.
PreparationSpec preparation_from_json(const nlohmann::json& j, const std::string& where);
std::string packing_key(const SpecimenSpec& spec);

struct CachedPacking {
  Packing packing;
  bool from_cache;
  std::filesystem::path file;
};

// Looks the spec up under `cache_dir`; deposits and stores it when missing. What comes back depends
// on the spec alone, never on what else the cache holds.
CachedPacking obtain_packing(const SpecimenSpec& spec, const std::filesystem::path& cache_dir, const ProgressSink& progress = {});

}  // namespace ugm
