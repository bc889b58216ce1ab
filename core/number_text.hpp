#pragma once
// Numbers in messages as a user wrote them: 40 rather than 40.000000, 0.35 rather than 0.350000.

#include <cstdio>
#include <string>

namespace ugm {

inline std::string number_text(double value, int significant_digits = 10) {
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", significant_digits, value);
  return text;
}

}  // namespace ugm
