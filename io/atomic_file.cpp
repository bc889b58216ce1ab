#include "io/atomic_file.hpp"

#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace ugm {

namespace {

// A temporary of this process and thread alone (a thread writes one file at a time). Two
// processes writing the same file at once (two tests on one packing cache under `ctest -j2`, two
// studies on one cache) would otherwise truncate each other's temporary, and the second rename
// would find nothing to move. They write the same content (a packing depends on its key alone), so
// whichever rename lands last wins.
std::filesystem::path unique_temporary_beside(const std::filesystem::path& path) {
  const std::size_t thread = std::hash<std::thread::id>{}(std::this_thread::get_id());
  return path.string() + ".partial-" + std::to_string(::getpid()) + "-" + std::to_string(thread);
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path temporary = unique_temporary_beside(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + temporary.string() + "'");
    out << content;
    out.flush();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw std::runtime_error("writing '" + path.string() + "' failed (disk full?)");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, error);
    throw std::runtime_error("cannot move '" + temporary.string() + "' to '" + path.string() + "'");
  }
}

void require_writable_folder(const std::filesystem::path& folder, const std::string& what) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error || !std::filesystem::is_directory(folder))
    throw std::runtime_error(what + " '" + folder.string() + "' cannot be created" + (error ? " (" + error.message() + ")" : std::string()));
  const std::filesystem::path probe = unique_temporary_beside(folder / ".ugmcalib-write-probe");
  {
    std::ofstream out(probe, std::ios::binary | std::ios::trunc);
    if (!(out << "probe\n") || !out.flush()) {
      std::filesystem::remove(probe, error);
      throw std::runtime_error(what + " '" + folder.string() + "' does not take files (read-only or full?)");
    }
  }
  std::filesystem::remove(probe, error);
}

}  // namespace ugm
