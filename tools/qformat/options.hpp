// windhover-qformat's command line (tools/qformat/main.cpp), parsed apart from the table so
// that the parser can be tested and fuzzed on its own (tests/fuzz/fuzz_tool_cli.cpp).
#pragma once

#include <string>

#include "tools/lib/cli/cli_parse.hpp"

namespace windhover::tools {

struct QformatOptions {
  std::string check_path;   ///< --check FILE; empty: not given
  std::string update_path;  ///< --update FILE; empty: not given
};

/// Parses windhover-qformat's argv into o; nothing is printed, nothing exits, nothing throws.
/// Refuses an empty FILE and --check with --update.
CliParse parse_qformat_options(int argc, const char* const* argv, QformatOptions& o);

}  // namespace windhover::tools
