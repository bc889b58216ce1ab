#include "core/parameter_declaration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/number_text.hpp"

namespace ugm {

bool PhysicalRange::contains(double value) const {
  if (!std::isfinite(value)) return false;
  const bool above = lower_included ? value >= lower : value > lower;
  const bool below = upper_included ? value <= upper : value < upper;
  return above && below;
}

std::string PhysicalRange::text(const std::string& symbol) const {
  const bool has_lower = std::isfinite(lower), has_upper = std::isfinite(upper);
  const std::string low = has_lower ? number_text(lower) + (lower_included ? " <= " : " < ") : "";
  const std::string high = has_upper ? std::string(upper_included ? " <= " : " < ") + number_text(upper) : "";
  if (has_lower && !has_upper) return symbol + (lower_included ? " >= " : " > ") + number_text(lower);
  if (!has_lower && !has_upper) return "a finite " + symbol;
  return low + symbol + high;
}

std::string ParameterDeclaration::option_flag() const {
  std::string flag = name;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return "--" + flag;
}

std::string ParameterDeclaration::expected() const { return physical.text(symbol); }

bool ParameterDeclaration::answers_to(const std::string& typed) const {
  return typed == name || std::find(aliases.begin(), aliases.end(), typed) != aliases.end();
}

void ParameterDeclaration::check(double value) const {
  if (!physical.contains(value))
    throw std::invalid_argument("parameter " + name + " = " + number_text(value) + ": expected " + expected());
}

}  // namespace ugm
