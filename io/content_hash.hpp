#pragma once
// SHA-256 (OpenSSL) of bytes or files, as lowercase hex: the identity of packings, experiments and
// parameter sets in caches and the run database.

#include <filesystem>
#include <string>
#include <vector>

namespace ugm {

std::string sha256_hex(const std::string& bytes);
// Hash of several files' names and contents, in the order given.
std::string sha256_of_files(const std::vector<std::filesystem::path>& files);

}  // namespace ugm
