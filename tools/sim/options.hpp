// windhover-sim's command line (tools/sim/main.cpp), parsed apart from the flight so that the
// parser can be tested and fuzzed on its own (tests/fuzz/fuzz_tool_cli.cpp).
#pragma once

#include <string>

#include "tools/lib/cli/cli_parse.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools {

struct SimOptions {
  Scenario scenario;  ///< the scenario flags (tools/lib/cli/scenario_cli.hpp) as a flight
  std::string scenario_path;  ///< --scenario FILE (an input no output may overwrite)
  std::string csv_path;
  std::string trace_path;
  bool json = false;
  std::string weights_path;
  std::string save_weights_path;
};

/// Parses windhover-sim's argv into o; nothing is printed, nothing exits, nothing throws.
CliParse parse_sim_options(int argc, const char* const* argv, SimOptions& o);

}  // namespace windhover::tools
