#include "io/input_file.hpp"

#include <stdexcept>
#include <system_error>

namespace ugm {

std::ifstream open_regular_file(const std::filesystem::path& file, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(file, error);  // follows links: a link to a FIFO is a FIFO
  if (error || status.type() == fs::file_type::not_found) {
    const std::string why = error && error != std::errc::no_such_file_or_directory ? error.message() : "no such file";
    throw std::invalid_argument(file.string() + ": cannot be read (" + why + "; " + what + ")");
  }
  if (status.type() != fs::file_type::regular)
    throw std::invalid_argument(file.string() + ": not a regular file (" +
                                (status.type() == fs::file_type::directory ? std::string("a folder")
                                 : status.type() == fs::file_type::fifo    ? std::string("a FIFO")
                                                                           : std::string("a device, socket or other special file")) +
                                "); expected " + what);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot be read (" + what + ")");
  return in;
}

std::string brief(const std::string& text, std::size_t limit) {
  if (text.size() <= limit) return text;
  return text.substr(0, limit) + "... (" + std::to_string(text.size()) + " characters)";
}

std::string printable(const std::string& text, std::size_t limit) {
  std::string out = brief(text, limit);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return out;
}

}  // namespace ugm
