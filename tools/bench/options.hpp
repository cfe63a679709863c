// windhover-canbench's command line (tools/bench/main.cpp), parsed apart from the benchmark so
// that the parser can be tested and fuzzed on its own (tests/fuzz/fuzz_tool_cli.cpp), and so
// that every bad flag is refused before a socket is opened.
#pragma once

#include <cstdint>
#include <string>

#include "tools/lib/cli/cli_parse.hpp"

namespace windhover::tools {

struct CanbenchOptions {
  std::string iface = "vcan0";
  std::uint64_t rounds = 10000;
  std::uint64_t frames = 200000;
  std::uint64_t warmup = 200;
  bool json = false;
};

/// Parses windhover-canbench's argv into o; nothing is printed, nothing exits, nothing throws,
/// no socket is opened.
CliParse parse_canbench_options(int argc, const char* const* argv, CanbenchOptions& o);

}  // namespace windhover::tools
