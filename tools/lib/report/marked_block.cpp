#include "tools/lib/report/marked_block.hpp"
#include "tools/lib/io/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace windhover::tools {

bool read_text_file(const std::string& path, std::string& text, std::string& why) {
  std::string error;
  if (read_input_file(path, InputKind::kDocument, text, error)) return true;
  // error is "PATH: reason"; the caller names the file itself.
  why = error.rfind(path + ": ", 0) == 0 ? error.substr(path.size() + 2) : error;
  return false;
}

bool find_marked_block(const std::string& text, const char* begin, const char* end, std::size_t& body_begin,
                       std::size_t& body_end) {
  const std::size_t b = text.find(begin);
  if (b == std::string::npos) return false;
  const std::size_t nl = text.find('\n', b);
  if (nl == std::string::npos) return false;
  const std::size_t e = text.find(end, nl);
  if (e == std::string::npos) return false;
  body_begin = nl + 1;
  body_end = e;
  return true;
}

}  // namespace windhover::tools
