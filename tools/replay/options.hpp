// windhover-replay's command line (tools/replay/main.cpp), parsed apart from the replay so that
// the parser can be tested and fuzzed on its own (tests/fuzz/fuzz_tool_cli.cpp).
#pragma once

#include <string>
#include <vector>

#include "tools/lib/cli/cli_parse.hpp"
#include "tools/lib/cli/scenario_cli.hpp"
#include "tools/lib/pil/qemu_process.hpp"
#include "tools/lib/replay/replay.hpp"

namespace windhover::tools {

struct ReplayToolOptions {
  std::string path;  ///< the trace
  bool parse_only = false;
  bool json = false;
  bool verbose = false;  ///< list the malformed lines of a bad trace (up to 8) before its summary line
  ReplayOptions replay;
  std::string weights_path;
  std::string plant_side_path;
  std::string target = "host";
  QemuOptions qemu;  ///< --qemu only; board and image follow from --target and --image
  std::string image_path;
  double tick_timeout_s = 10.0;
  /// The scenario flags given on the command line (flags.options is empty): they override
  /// the trace's header.
  ScenarioFlags flags;
  std::vector<std::string> given;
  [[nodiscard]] bool is_given(const std::string& flag) const;
};

/// The scenario flags given on o's command line written over flags (read from the trace's header).
void override_given_flags(const ReplayToolOptions& o, ScenarioFlags& flags);

/// Parses windhover-replay's argv into o; nothing is printed, nothing exits, nothing throws.
/// Bad arguments exit 2 like a bad trace (CLI11's own codes are 100 and up); --help exits 0.
/// Also refuses --scenario and the combinations of --target with flags it does not go with.
CliParse parse_replay_options(int argc, const char* const* argv, ReplayToolOptions& o);

}  // namespace windhover::tools
