// libFuzzer target for the two readers of other people's files: the curve CSV parser and the
// experiment loader (experiment.json with one curve file beside it). An input is the JSON, a line
// "===", then the CSV; without the separator it is fed to the CSV parser alone. Bad input must end
// in std::invalid_argument (the loader's one way to refuse); any other exception, a crash, a hang
// or a sanitizer report is a finding. Built and run by scripts/fuzz.sh, corpus in bench/fuzz/corpus.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "io/curve_csv.hpp"
#include "io/experiment.hpp"

namespace {

const std::filesystem::path& scratch_folder() {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path f = std::filesystem::temp_directory_path() / ("ugmcalib-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(f);
    return f;
  }();
  return folder;
}

void write(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string separator = "\n===\n";
  const std::size_t at = input.find(separator);
  try {
    if (at == std::string::npos) {
      std::istringstream in(input);
      (void)ugm::parse_curve_csv(in, "fuzz.csv");
    } else {
      const std::filesystem::path& folder = scratch_folder();
      write(folder / "experiment.json", input.substr(0, at));
      write(folder / "r1_curve.csv", input.substr(at + separator.size()));
      (void)ugm::load_experiment(folder.string());
    }
  } catch (const std::invalid_argument&) {
    // refused with a message: what bad input must get
  }
  return 0;
}
