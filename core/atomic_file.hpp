#pragma once
// Files are written whole or not at all: a temporary beside the target, then a rename, so a crash
// or a full disk never leaves a half-written result where a user expects a complete one.

#include <filesystem>
#include <string>

namespace ugm {

void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace ugm
