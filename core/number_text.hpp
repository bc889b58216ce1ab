#pragma once
// Numbers in messages as a user wrote them: 40 rather than 40.000000, 0.35 rather than 0.350000.

#include <cstdio>
#include <string>

namespace ugm {

inline std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

}  // namespace ugm
