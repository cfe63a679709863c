#include "tools/lib/cli/cli_parse.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <sstream>
#include <utility>

namespace windhover::tools {

CliParse cli_error(int exit_code, std::string message) {
  CliParse p;
  p.exit_code = exit_code;
  p.err = std::move(message);
  p.err += '\n';
  return p;
}

CliParse parse_cli(CLI::App& app, int argc, const char* const* argv) {
  CliParse p;
  try {
    app.parse(argc, argv);
    p.run = true;
  } catch (const CLI::ParseError& e) {
    std::ostringstream out;
    std::ostringstream err;
    p.exit_code = app.exit(e, out, err);
    p.out = out.str();
    p.err = err.str();
  }
  return p;
}

int finish(const CliParse& p) {
  if (!p.out.empty()) std::fputs(p.out.c_str(), stdout);
  if (!p.err.empty()) std::fputs(p.err.c_str(), stderr);
  std::fflush(stdout);
  return p.exit_code;
}

}  // namespace windhover::tools
