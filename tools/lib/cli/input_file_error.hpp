// Thrown from a flag's check when the file it names is missing, unreadable or malformed: the
// parse stops with exit code 2 (docs/cli.md), the code of every other bad input file, rather
// than CLI11's 105 for a refused value; parse_cli() reports it like any other parse error.
// Included by the .cpp files that build a command line (it needs CLI11's classes).
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <utility>

namespace windhover::tools {

inline constexpr int kExitBadInput = 2;  ///< docs/cli.md: bad input found after the flags were parsed

class InputFileError : public CLI::ParseError {
 public:
  explicit InputFileError(std::string message)
      : CLI::ParseError("InputFileError", std::move(message), kExitBadInput) {}
};

}  // namespace windhover::tools
