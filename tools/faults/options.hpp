// windhover-faults' command line (tools/faults/main.cpp), parsed apart from the campaign so
// that the parser can be tested and fuzzed on its own (tests/fuzz/fuzz_tool_cli.cpp).
#pragma once

#include <string>
#include <vector>

#include "tools/lib/cli/cli_parse.hpp"

namespace windhover::tools {

struct FaultsOptions {
  std::vector<std::string> trajectories;  ///< default: all six
  std::vector<std::string> faults;        ///< default: the documented case list
  unsigned seeds = 5;
  std::string estimator = "nominal";
  std::string payload = "step";
  double duration_s = 15.0;
  std::string sensors = "ideal";
  bool json = false;
};

/// The default fault cases: lost frames and short bursts (must keep tracking), timing faults,
/// corruption, and sensor loss or freeze beyond the timeout (must engage the failsafe).
const std::vector<std::string>& default_fault_cases();

/// The default cases on real sensors (--sensors mocap, gnss; empty for ideal): the faults of
/// the profile's sensors (docs/faults.md, "Faults of the sensors").
const std::vector<std::string>& default_sensor_fault_cases(const std::string& profile);

/// Parses windhover-faults' argv into o; nothing is printed, nothing exits, nothing throws.
CliParse parse_faults_options(int argc, const char* const* argv, FaultsOptions& o);

}  // namespace windhover::tools
