#pragma once
// Named numeric parameters of a model variant, as the registry, the run database and the command
// line exchange them. Keys carry their unit where they have one (`cw`, `sigma_w_MPa`, ...); what
// each key is, is declared in the registry's parameter table (core/parameter_declaration.hpp).

#include <map>
#include <string>

namespace ugm {

using ParameterSet = std::map<std::string, double>;

}  // namespace ugm
