#include "core/parameter_set.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace ugm {

ParameterReader::ParameterReader(std::string variant_name, const ParameterSet& given,
                                 std::initializer_list<std::string> accepted)
    : variant_name_(std::move(variant_name)), given_(given) {
  const std::vector<std::string> keys(accepted);
  for (const auto& [key, value] : given) {
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      std::string expected;
      for (const auto& k : keys) expected += (expected.empty() ? "" : ", ") + k;
      throw std::invalid_argument("model variant '" + variant_name_ + "': unknown parameter '" +
                                  key + "' (value " + std::to_string(value) + "); expected " +
                                  (expected.empty() ? std::string("no parameters") : expected));
    }
  }
}

double ParameterReader::get(const std::string& key, double default_value) const {
  const auto found = given_.find(key);
  return found == given_.end() ? default_value : found->second;
}

}  // namespace ugm
