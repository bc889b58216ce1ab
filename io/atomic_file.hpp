#pragma once
// Files are written whole or not at all: a temporary beside the target, then a rename, so a crash
// or a full disk never leaves a half-written result where a user expects a complete one.

#include <filesystem>
#include <string>

namespace ugm {

void write_file_atomically(const std::filesystem::path& path, const std::string& content);

// Creates `folder` if needed and proves it takes a file (writes and removes a probe), so a study
// learns before its first simulation, not after its last, that its results could not be written.
// Throws std::runtime_error naming the folder and why.
void require_writable_folder(const std::filesystem::path& folder, const std::string& what = "output folder");

}  // namespace ugm
