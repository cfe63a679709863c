// Output files that appear only when complete: a program writes PATH under a temporary name in
// the same directory and renames it to PATH on success, so a failed or killed run never leaves
// a partial file under the name the user asked for. Standard output is checked the same way:
// a write error there (a full disk, a closed pipe) is an error, not a silent success.
#pragma once

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>

namespace windhover::tools {

/// True if path names something that is not a regular file (/dev/null, /dev/stdout, a FIFO):
/// such a target is written directly, a temporary beside it would be wrong.
inline bool is_special_file(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  return !ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st) &&
         !std::filesystem::is_directory(st);
}

/// The name PATH is written under until it is complete: PATH.partial-PID (same directory, so
/// the final rename is atomic). Special files are written directly (their own name).
inline std::string partial_name(const std::string& path) {
  if (path.empty() || is_special_file(path)) return path;
  return path + ".partial-" + std::to_string(::getpid());
}

/// Moves the complete temporary file to path; on failure removes it and says why in error.
inline bool publish_file(const std::string& partial, const std::string& path, std::string& error) {
  if (partial == path) return true;
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) {
    std::filesystem::remove(partial, ec);
    error = path + ": " + ec.message();
    return false;
  }
  return true;
}

/// Removes an unfinished temporary file (nothing for a special file written directly).
inline void discard_file(const std::string& partial, const std::string& path) {
  if (partial == path) return;
  std::error_code ec;
  std::filesystem::remove(partial, ec);
}

/// Checks before any work that path can be created (its directory exists and is writable, it
/// is not a directory): creates and removes its temporary. False with the reason in error.
inline bool can_create_file(const std::string& path, std::string& error) {
  std::error_code ec;
  if (path.empty()) {
    error = "empty file name";
    return false;
  }
  if (std::filesystem::is_directory(path, ec)) {
    error = path + ": is a directory";
    return false;
  }
  const std::string partial = partial_name(path);
  std::FILE* f = std::fopen(partial.c_str(), partial == path ? "a" : "w");
  if (f == nullptr) {
    error = path + ": " + std::strerror(errno);
    return false;
  }
  std::fclose(f);
  discard_file(partial, path);
  return true;
}

/// Flushes standard output; on a write error prints "PROGRAM: cannot write standard output:
/// REASON" on stderr and returns false (the caller exits non-zero).
inline bool stdout_ok(const char* program) {
  errno = 0;
  if (std::fflush(stdout) == 0 && std::ferror(stdout) == 0) return true;
  const int e = errno != 0 ? errno : EIO;
  std::fprintf(stderr, "%s: cannot write standard output: %s\n", program, std::strerror(e));
  return false;
}

}  // namespace windhover::tools
