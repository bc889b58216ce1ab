#pragma once
// Ids that become parts of file names (fit_<id>.json, scatter_<id>.png, simulate_<id>/) come from
// other people's files. Only a documented, boring character set is allowed, so an id can never
// name a folder above the output folder, a hidden file, or something a shell or gnuplot reads as
// syntax: letters, digits, '_', '-' and '.', not starting with '.', 1 to 100 characters (short
// enough that any prefix and extension of ours stays under the 255-byte file-name limit).

#include <cstddef>
#include <string>

namespace ugm {

inline constexpr std::size_t max_safe_file_stem_length = 100;
inline constexpr const char* safe_file_stem_rule =
    "1 to 100 characters among letters, digits, '_', '-' and '.', not starting with '.'";

inline bool is_safe_file_stem(const std::string& text) {
  if (text.empty() || text.size() > max_safe_file_stem_length || text.front() == '.') return false;
  for (char c : text) {
    const bool letter_or_digit = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (!letter_or_digit && c != '_' && c != '-' && c != '.') return false;
  }
  return true;
}

}  // namespace ugm
