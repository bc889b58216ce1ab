#pragma once
// Named numeric parameters of a model variant, as the registry, the run database and the command
// line exchange them. Keys carry their unit where they have one (`cw`, `size_exponent`, ...).

#include <initializer_list>
#include <map>
#include <string>

namespace ugm {

using ParameterSet = std::map<std::string, double>;

// Reads the parameters a variant accepts and refuses any other key, naming the variant, the key
// and what was expected: a typo in a parameter name must not silently fall back to a default.
class ParameterReader {
 public:
  ParameterReader(std::string variant_name, const ParameterSet& given,
                  std::initializer_list<std::string> accepted);
  double get(const std::string& key, double default_value) const;

 private:
  std::string variant_name_;
  const ParameterSet& given_;
};

}  // namespace ugm
