#pragma once
// Opening a file someone else named. A FIFO, a device or a socket would block or never end, so
// only a regular file (or a link to one) is opened; anything else is refused by name.

#include <filesystem>
#include <fstream>
#include <string>

namespace ugm {

// `what` says what the file is for ("the curve file named by the experiment"); throws
// std::invalid_argument naming the file when it is missing, not a regular file, or unreadable.
std::ifstream open_regular_file(const std::filesystem::path& file, const std::string& what);

// At most `limit` characters of a text for a message, marked when cut: a 200 MB one-line file
// must not become a 200 MB error.
std::string brief(const std::string& text, std::size_t limit = 200);

// A text from a file made safe to print on a terminal: control characters (a newline that fakes a
// line of output, an escape sequence that rewrites the screen) become '?', and it is kept brief.
std::string printable(const std::string& text, std::size_t limit = 200);

}  // namespace ugm
