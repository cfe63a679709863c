#include "tools/lib/report/marked_block.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace windhover::tools {

bool read_text_file(const std::string& path, std::string& text, std::string& why) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    why = "is a directory";
    return false;
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    why = errno != 0 ? std::strerror(errno) : "cannot open";
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) {
    why = "read error";
    return false;
  }
  text = ss.str();
  return true;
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
