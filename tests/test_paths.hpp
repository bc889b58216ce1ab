#pragma once
// Where tests find their fixtures and where they may write: one empty folder per test under the
// system's temporary directory (named after the test, so runs do not step on each other).

#include <filesystem>
#include <string>

namespace ugm::test {

inline const std::filesystem::path fixtures = std::filesystem::path(UGM_TEST_SOURCE_DIR) / "experiments";

// An empty folder /tmp/ugm_test_<name>; with create = false it is only emptied (removed).
inline std::filesystem::path scratch(const std::string& name, bool create = true) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("ugm_test_" + name);
  std::filesystem::remove_all(dir);
  if (create) std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace ugm::test
