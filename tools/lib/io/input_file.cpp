#include "tools/lib/io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "tools/lib/io/output_file.hpp"
#include <vector>

namespace windhover::tools {

namespace {

constexpr std::uint64_t kMiB = 1024ULL * 1024ULL;

const char* kind_name(InputKind kind) {
  switch (kind) {
    case InputKind::kScenario: return "a scenario file";
    case InputKind::kWeights: return "a weights file";
    case InputKind::kTrace: return "a trace";
    case InputKind::kFlightCsv: return "a recorded flight";
    case InputKind::kDocument: return "a document";
    case InputKind::kImage: return "a firmware image";
  }
  return "an input file";
}

std::string size_text(std::uint64_t bytes) {
  return bytes % kMiB == 0 ? std::to_string(bytes / kMiB) + " MiB" : std::to_string(bytes) + " bytes";
}

const char* not_regular(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory";
  if (S_ISFIFO(mode)) return "is a FIFO, not a regular file";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "is a device, not a regular file";
  if (S_ISSOCK(mode)) return "is a socket, not a regular file";
  return nullptr;
}

}  // namespace

std::uint64_t input_size_limit(InputKind kind) {
  switch (kind) {
    case InputKind::kScenario: return 1 * kMiB;
    case InputKind::kWeights: return 16 * kMiB;
    case InputKind::kTrace: return 2048 * kMiB;
    case InputKind::kFlightCsv: return 1024 * kMiB;
    case InputKind::kDocument: return 16 * kMiB;
    case InputKind::kImage: return 64 * kMiB;
  }
  return 1 * kMiB;
}

bool check_input_file(const std::string& path, InputKind kind, std::string& error) {
  if (path.empty()) {
    error = "empty file name";
    return false;
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  if (const char* why = not_regular(st.st_mode)) {
    error = path + ": " + why;
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    error = path + ": not a regular file";
    return false;
  }
  const std::uint64_t limit = input_size_limit(kind);
  if (static_cast<std::uint64_t>(st.st_size) > limit) {
    error = path + ": is " + std::to_string(st.st_size) + " bytes, more than the " + size_text(limit) + " " +
            kind_name(kind) + " may have";
    return false;
  }
  return true;
}

bool read_input_file(const std::string& path, InputKind kind, std::string& text, std::string& error) {
  if (!check_input_file(path, kind, error)) return false;
  // O_NONBLOCK: a FIFO swapped in after the check does not block the open.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    error = path + ": not a regular file";
    return false;
  }
  const std::uint64_t limit = input_size_limit(kind);
  text.clear();
  std::vector<char> buf(64 * 1024);
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      error = path + ": " + std::strerror(errno);
      ::close(fd);
      return false;
    }
    if (n == 0) break;
    text.append(buf.data(), static_cast<std::size_t>(n));
    if (text.size() > limit) {
      ::close(fd);
      error = path + ": more than the " + size_text(limit) + " " + kind_name(kind) + " may have";
      return false;
    }
  }
  ::close(fd);
  return true;
}

namespace {

/// Where path lives: device and inode if it exists, else its resolved absolute name.
struct Identity {
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
  std::string name;
};

Identity identity(const std::string& path) {
  Identity id;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    id.exists = true;
    id.dev = st.st_dev;
    id.ino = st.st_ino;
  }
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  id.name = ec ? path : abs.string();
  return id;
}

bool same(const Identity& a, const Identity& b) {
  if (a.exists && b.exists) return a.dev == b.dev && a.ino == b.ino;
  return !a.exists && !b.exists && a.name == b.name;
}

}  // namespace

bool check_output_paths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs,
                        std::string& error) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const NamedPath& o = outputs[i];
    if (o.path.empty()) continue;
    const std::string named = o.flag + " " + o.path;
    const bool special = is_special_file(o.path);
    if (!special) {
      std::string why;
      if (!can_create_file(o.path, why)) {
        // can_create_file says "PATH: reason".
        error = o.flag + " " + why;
        return false;
      }
    }
    const Identity id = identity(o.path);
    for (const NamedPath& in : inputs) {
      if (in.path.empty()) continue;
      if (special && !id.exists) continue;
      const Identity other = identity(in.path);
      if (other.exists && id.exists && same(id, other) && !special) {
        error = named + ": is the same file as " + in.flag + " " + in.path + " (it would be overwritten)";
        return false;
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      const NamedPath& p = outputs[j];
      if (p.path.empty() || special || is_special_file(p.path)) continue;
      if (same(id, identity(p.path))) {
        error = named + ": is the same file as " + p.flag + " " + p.path + " (one output would replace the other)";
        return false;
      }
    }
  }
  return true;
}

bool check_toml_nesting(std::string_view text, int max_depth, int max_dots, std::string& error) {
  std::vector<char> stack;  // '[' array, '{' inline table
  bool key = true;          // reading a key (or a table header) rather than a value
  int dots = 0;
  std::size_t line = 1;
  std::size_t line_start = 0;
  const auto fail = [&](std::size_t i, const char* why) {
    error = std::to_string(line) + ":" + std::to_string(i - line_start + 1) + ": " + why;
    return false;
  };
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      line_start = i + 1;
      if (stack.empty()) {
        key = true;
        dots = 0;
      }
      continue;
    }
    if (c == '#') {
      while (i + 1 < n && text[i + 1] != '\n') ++i;
      continue;
    }
    if (c == '"' || c == '\'') {
      const bool multi = i + 2 < n && text[i + 1] == c && text[i + 2] == c;
      const std::string_view close = multi ? std::string_view(text.data() + i, 3) : std::string_view(text.data() + i, 1);
      std::size_t j = i + close.size();
      while (j < n) {
        if (c == '"' && text[j] == '\\') {
          j += 2;
          continue;
        }
        if (text[j] == '\n') {
          if (!multi) break;  // an unterminated string: the parser says so
          ++line;
          line_start = j + 1;
        }
        if (text.substr(j, close.size()) == close) break;
        ++j;
      }
      i = j < n && text[j] != '\n' ? j + close.size() - 1 : (j < n ? j - 1 : n);
      continue;
    }
    if (key && c == '}' && !stack.empty()) {  // an empty inline table, or a trailing comma
      stack.pop_back();
      key = false;
      continue;
    }
    if (key) {
      if (c == '=') {
        key = false;
        dots = 0;
      } else if (c == '.' && ++dots > max_dots) {
        return fail(i, "a key of more dotted parts than a scenario file may have");
      }
      continue;
    }
    if (c == '[' || c == '{') {
      stack.push_back(c);
      if (static_cast<int>(stack.size()) > max_depth) return fail(i, "arrays or tables nested too deep");
      if (c == '{') key = true;
    } else if ((c == ']' || c == '}') && !stack.empty()) {
      stack.pop_back();
    } else if (c == ',' && !stack.empty() && stack.back() == '{') {
      key = true;
      dots = 0;
    }
  }
  return true;
}

}  // namespace windhover::tools
