#pragma once
// The instrument as a role of the model (issue 15): how the loading machine's record relates to
// what the specimen did. A model of the test, not of the grains: it never enters a simulation (nor
// its key); it is applied to the measured curve as the loader reads it, and the synthetic
// laboratory plants it in the piston record it writes.
// Base `as-recorded`: the record is the specimen's compression once the stated machine compliance
// is taken off (DATA.md). Variant `miscalibrated`: the stated compliance is off by dC and the zero
// of the record by a seating offset s, so the record reads u_record = u + dC P + s; the variant takes
// them off again. dC = s = 0 is the base model.

#include <string>
#include <vector>

#include "core/parameter_set.hpp"
#include "core/units.hpp"

namespace ugm {

class Instrument {
 public:
  virtual ~Instrument() = default;
  virtual std::string name() const = 0;
  virtual ParameterSet parameters() const = 0;
  // What the record says for a specimen compression u at force P, and the inverse.
  virtual double recorded_m(double compression_m, double force_N) const = 0;
  virtual double corrected_m(double recorded_m, double force_N) const = 0;
};

class AsRecorded final : public Instrument {
 public:
  static constexpr const char* registry_name = "as-recorded";
  std::string name() const override { return registry_name; }
  ParameterSet parameters() const override { return {}; }
  double recorded_m(double compression_m, double) const override { return compression_m; }
  double corrected_m(double recorded_m, double) const override { return recorded_m; }
};

class MiscalibratedInstrument final : public Instrument {
 public:
  static constexpr const char* registry_name = "miscalibrated";
  MiscalibratedInstrument(double compliance_error_mm_per_kN, double seating_offset_mm)
      : compliance_error_mm_per_kN_(compliance_error_mm_per_kN), seating_offset_mm_(seating_offset_mm) {}
  std::string name() const override { return registry_name; }
  ParameterSet parameters() const override {
    return {{"compliance_error_mm_per_kN", compliance_error_mm_per_kN_}, {"seating_offset_mm", seating_offset_mm_}};
  }
  double recorded_m(double compression_m, double force_N) const override { return compression_m + error_m(force_N); }
  double corrected_m(double recorded_m, double force_N) const override { return recorded_m - error_m(force_N); }

 private:
  double error_m(double force_N) const {
    return units::mm_to_m(compliance_error_mm_per_kN_ * units::N_to_kN(force_N) + seating_offset_mm_);
  }
  double compliance_error_mm_per_kN_, seating_offset_mm_;
};

}  // namespace ugm
