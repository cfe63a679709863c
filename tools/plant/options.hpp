// windhover-plant's command line (tools/plant/main.cpp), parsed apart from the bus so that the
// parser can be tested and fuzzed on its own (tests/fuzz/fuzz_tool_cli.cpp).
#pragma once

#include "tools/lib/canproc/bus_setup.hpp"
#include "tools/lib/canproc/plant_driver.hpp"
#include "tools/lib/cli/cli_parse.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools {

struct PlantOptions {
  Scenario scenario;
  ProcessFlags proc;
  PlantDriverSettings drive;
  double linger_ms = 100.0;
  int rt_priority = 0;
};

/// Parses windhover-plant's argv into o; nothing is printed, nothing exits, nothing throws,
/// and the bus is not touched.
CliParse parse_plant_options(int argc, const char* const* argv, PlantOptions& o);

}  // namespace windhover::tools
