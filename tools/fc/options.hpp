// windhover-fc's command line (tools/fc/main.cpp), parsed apart from the bus so that the parser
// can be tested and fuzzed on its own (tests/fuzz/fuzz_tool_cli.cpp).
#pragma once

#include <string>

#include "tools/lib/canproc/bus_setup.hpp"
#include "tools/lib/canproc/fc_driver.hpp"
#include "tools/lib/cli/cli_parse.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools {

struct FcOptions {
  Scenario scenario;
  ProcessFlags proc;
  FcDriverSettings drive;
  int rt_priority = 0;
  std::string weights_path;  ///< pre-trained estimator networks (windhover-train, --save-weights)
};

/// Parses windhover-fc's argv into o; nothing is printed, nothing exits, nothing throws, and
/// the bus is not touched.
CliParse parse_fc_options(int argc, const char* const* argv, FcOptions& o);

}  // namespace windhover::tools
