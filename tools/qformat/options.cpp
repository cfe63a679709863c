#include "tools/qformat/options.hpp"

#include <CLI/CLI.hpp>

#include "tools/lib/cli/checks.hpp"

namespace windhover::tools {

CliParse parse_qformat_options(int argc, const char* const* argv, QformatOptions& o) {
  CLI::App app{
      "Prints the Markdown table of windhover's fixed-point formats and saturating integer "
      "conversions (range, resolution, rounding, saturation), computed from firmware/math."};
  auto* check = app.add_option("--check", o.check_path,
                               "exit 1 unless FILE holds exactly the current table between the markers")
                    ->option_text("FILE")
                    ->check(file_name());
  app.add_option("--update", o.update_path, "rewrite the table between the markers in FILE")
      ->option_text("FILE")
      ->check(file_name())
      ->excludes(check);
  return parse_cli(app, argc, argv);
}

}  // namespace windhover::tools
