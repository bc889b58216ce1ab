#pragma once
// A run as a message between processes (the MPI worker ranks, calib/mpi_run_farm.hpp): the test to
// simulate and its result, as JSON sent in CBOR. CBOR carries every double as its 8 bytes (and NaN,
// which JSON text cannot), so a result received is bit-identical to the one simulated.
//
// The request carries the experiment's test definition only (what `simulate` reads), not its
// measurements, and the simulation key the sender computed: the receiver recomputes the key from
// what it decoded and refuses the run if the two differ, so a message can never simulate another
// test than the one the run database will record.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/simulation.hpp"

namespace ugm {

struct SimulationRequest {
  Experiment experiment;      // the test definition; no repetitions (target porosity made explicit)
  ModelParameters parameters;
  RunOptions options;
  std::string simulation_key;
};

nlohmann::json simulation_request_json(const Experiment& experiment, const ModelParameters& parameters, const RunOptions& options);
// Throws std::invalid_argument naming the field that is missing or wrong, or the two keys when the
// decoded test is not the one sent.
SimulationRequest simulation_request_from_json(const nlohmann::json& j);

nlohmann::json run_result_json(const RunResult& result);
RunResult run_result_from_json(const nlohmann::json& j);

std::vector<std::uint8_t> to_message(const nlohmann::json& j);
nlohmann::json from_message(const std::vector<std::uint8_t>& bytes);

}  // namespace ugm
