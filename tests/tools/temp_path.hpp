// Temporary file names for the tools tests, unique per process so that parallel CTest runs of
// the discovered tests do not trample each other's files.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace windhover::tools::test {

inline std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("windhover_tools_" + std::to_string(::getpid()) + "_" + name);
}

}  // namespace windhover::tools::test
