#pragma once
// What a model parameter is, declared once by the role or variant that owns it (core/model_registry):
// its name (the key everywhere: command-line flag, fit name, JSON, database, simulation key), unit,
// default, the values that are physical and the default bounds of a fit. Everything that lists
// parameters derives from these declarations (LAMMPS GRANULAR's sub-models each declare their
// coefficients the same way, STYLE.md).

#include <string>
#include <vector>

namespace ugm {

// An interval with each end open or closed, unbounded where infinite.
struct PhysicalRange {
  double lower;
  double upper;
  bool lower_included;
  bool upper_included;

  bool contains(double value) const;          // finite and inside
  std::string text(const std::string& symbol) const;  // "0 < cw <= 1", "m > 0"
};

struct ParameterDeclaration {
  std::string name;          // with its unit where it has one: E_GPa, sigma_w_MPa, cw, beta
  std::string symbol;        // the short name messages use: E, sigma_w, cw
  std::vector<std::string> aliases;  // other names a user may type for it: E, sigma_w, Cw
  std::string unit;          // "GPa", "MPa"; empty: dimensionless
  double default_value;      // the paper's Table 3, or, for a variant's own parameter, where it is the base model
  PhysicalRange physical;   // what the simulator accepts
  double search_lower;       // a fit's default bounds: inside `physical`, wide enough for any aggregate
  double search_upper;
  std::string meaning;       // one line
  bool fitted_by_default = false;  // `fit` fits it unless --fit says otherwise (the paper's E, sigma_w, Cw)

  std::string option_flag() const;  // "--" + name with '-' for '_': --E-GPa, --sigma-w-MPa, --mu-wall
  std::string expected() const;     // physical.text(symbol): "0 < cw <= 1"
  bool answers_to(const std::string& typed) const;  // its name or one of its aliases
  // Throws std::invalid_argument naming the parameter, the value and what was expected.
  void check(double value) const;
};

}  // namespace ugm
