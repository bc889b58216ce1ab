#pragma once
// The version of the simulated physics: the contact laws, failure, weakening, integration, loading
// control and sieve analysis. Two runs with the same inputs and the same physics version give the
// same results bit for bit, so the run database answers a repeated run from its record. Bump it
// with every change that alters a simulated result for given inputs (the shipped synthetic
// datasets are then regenerated: their regeneration test fails until they are).
namespace ugm {
inline constexpr const char* physics_version = "physics-3";  // 3: I-controlled head with seating boost (issue 3)
}  // namespace ugm
