// windhover-pil's command line (tools/pil/main.cpp), parsed apart from the flight so that the
// parser can be tested and fuzzed on its own (tests/fuzz/fuzz_tool_cli.cpp).
#pragma once

#include <string>

#include "tools/lib/cli/cli_parse.hpp"
#include "tools/lib/pil/qemu_process.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools {

struct PilOptions {
  Scenario scenario;
  QemuOptions qemu;  ///< image: the cortex-m7 preset's default build unless --image
  std::string trace_path;
  bool json = false;
  bool compare = false;
  bool verbose = false;       ///< QEMU's own output on stderr when the image fails
  std::string scenario_path;  ///< --scenario FILE (an input no output may overwrite)
  double tick_timeout_s = 10.0;
  /// --realtime: the image in timer mode, the plant on the wall clock (realtime_flight.hpp).
  bool realtime = false;
  double plant_phase = 0.5;        ///< --plant-phase
  int time_scale = 1;              ///< --time-scale
  bool compare_lockstep = false;   ///< --compare-lockstep: also fly the lockstep PIL run
  std::string ticks_csv_path;      ///< --ticks-csv FILE: one row per SysTick tick
};

/// Parses windhover-pil's argv into o (default_image: --image's default); nothing is printed,
/// nothing exits, nothing throws.
CliParse parse_pil_options(int argc, const char* const* argv, const std::string& default_image, PilOptions& o);

}  // namespace windhover::tools
