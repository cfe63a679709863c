// A program's command line parsed without leaving the parser: no exit(), no printing, no
// exception (each program's parse_*_options() uses it; tests/fuzz/fuzz_tool_cli.cpp fuzzes them).
#pragma once

#include "tools/lib/cli/cli_fwd.hpp"

#include <string>

namespace windhover::tools {

/// The outcome of parsing a command line. run: the options are complete and valid, run the
/// program. Otherwise main() prints out (the --help text) on stdout and err (the error) on
/// stderr, and returns exit_code: what CLI11_PARSE's app.exit() printed and returned, or the
/// program's own code and message for a combination of flags it refuses.
struct CliParse {
  bool run = false;
  int exit_code = 0;
  std::string out;
  std::string err;
};

/// A refused command line: exit code and the error line (newline added).
CliParse cli_error(int exit_code, std::string message);

/// app.parse(argc, argv); a CLI11 parse error (--help included) is turned into the text and exit
/// code app.exit() would have printed and returned.
CliParse parse_cli(CLI::App& app, int argc, const char* const* argv);

/// What main() does with a parse that does not run: prints out and err, returns exit_code.
int finish(const CliParse& p);

}  // namespace windhover::tools
