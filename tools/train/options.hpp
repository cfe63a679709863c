// windhover-train's command line (tools/train/main.cpp), parsed apart from the training so
// that the parser can be tested and fuzzed on its own (tests/fuzz/fuzz_tool_cli.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tools/lib/cli/cli_parse.hpp"

namespace windhover::tools {

struct TrainOptions {
  std::vector<std::string> csv_paths;
  std::string out_path;
  int epochs = 200;
  std::uint64_t seed = 1;
  bool json = false;
  double from_s = 0.0;
  double to_s = 1e9;
  bool given_to = false;  ///< --to given (else: up to the end)
};

/// Parses windhover-train's argv into o; nothing is printed, nothing exits, nothing throws.
/// Refuses --to at or before --from (exit 2).
CliParse parse_train_options(int argc, const char* const* argv, TrainOptions& o);

}  // namespace windhover::tools
