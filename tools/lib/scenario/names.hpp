// The names of a registry table (the estimators' modes, the payload and wind profiles, the
// trajectories) as the strings a command-line check or a scenario file's choice takes, so that
// every flag, help text and file key lists what the one table holds.
#pragma once

#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace windhover::tools {

/// Every name of a table of string_views (e.g. estimation::kModeNames).
template <class Table>
std::vector<std::string> names_of(const Table& table) {
  std::vector<std::string> out;
  for (const auto& e : table) {
    if constexpr (std::is_convertible_v<decltype(e), std::string_view>) {
      out.emplace_back(e);
    } else {
      out.emplace_back(e.name);
    }
  }
  return out;
}

/// The names of a profile table (sitl::kPayloadProfiles, sitl::kWindProfiles) that the
/// command line selects.
template <class Table>
std::vector<std::string> command_line_names(const Table& table) {
  std::vector<std::string> out;
  for (const auto& e : table) {
    if (e.on_command_line) out.emplace_back(e.name);
  }
  return out;
}

}  // namespace windhover::tools
