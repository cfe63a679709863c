// windhover-wcet's command line (tools/wcet/main.cpp), parsed apart from the timing so that
// the parser can be tested and fuzzed on its own (tests/fuzz/fuzz_tool_cli.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tools/lib/cli/cli_parse.hpp"
#include "tools/lib/scenario/scenario.hpp"
#include "tools/lib/timing/stream.hpp"
#include "tools/lib/timing/target.hpp"

namespace windhover::tools::wcet {

struct WcetOptions {
  Scenario scenario;  ///< the scenario flags; defaults --estimator neuro --wind step
  std::string scenario_path;  ///< --scenario FILE (an input no output may overwrite)
  std::string target = "host";
  std::uint64_t ticks = 0;  ///< 0: the target's default
  bool json = false;
  bool cold = false;
  std::size_t evict_mib = 64;
  int rt_priority = 80;
  int cpu = -2;  ///< -2: the last CPU
  std::string histogram_path;
  std::string stream_out;
  long long callgrind_tick = -1;
  std::vector<Episode> cycle;  ///< --episodes
  TargetOptions topt;
  WorkSchedule sched;
};

/// Parses windhover-wcet's argv into o; nothing is printed, nothing exits, nothing throws.
/// Refuses --batch-tick-budget without the units it packs and unknown --episodes kinds (exit 2).
CliParse parse_wcet_options(int argc, const char* const* argv, WcetOptions& o);

}  // namespace windhover::tools::wcet
