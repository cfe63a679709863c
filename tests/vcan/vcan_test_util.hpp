// What the vcan tests share: the interface they run on, the path of a program in the build's
// bin/ (WINDHOVER_BIN_DIR, set by tests/vcan/CMakeLists.txt), and a program's --json output.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "child_process.hpp"

namespace windhover::testing {

/// WINDHOVER_VCAN_IFACE, or vcan0.
inline std::string iface() {
  const char* e = std::getenv("WINDHOVER_VCAN_IFACE");
  return e != nullptr ? e : "vcan0";
}

#ifdef WINDHOVER_BIN_DIR
inline std::string bin(const std::string& name) { return std::string(WINDHOVER_BIN_DIR) + "/" + name; }
#endif

/// The JSON object in file p; a test failure (and an empty object) if it is not one.
inline nlohmann::json read_json(const std::filesystem::path& p) {
  const std::string s = slurp(p);
  try {
    return nlohmann::json::parse(s);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << p << " is not one JSON object: " << e.what() << "\n" << s;
    return nlohmann::json::object();
  }
}

}  // namespace windhover::testing
