#include "tools/lib/cli/cli_parse.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

namespace windhover::tools {

CliParse cli_error(int exit_code, std::string message) {
  CliParse p;
  p.exit_code = exit_code;
  p.err = std::move(message);
  p.err += '\n';
  return p;
}

namespace {

/// CLI11 drops the empty items of a delimited list ("drop:0.1,,burst" would fly two cases
/// and say nothing): such a value is refused before the parse, with the flag's name.
std::string empty_list_item(const CLI::App& app, int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.rfind("--", 0) != 0) continue;
    const std::size_t eq = arg.find('=');
    const std::string name = arg.substr(0, eq);
    const CLI::Option* opt = app.get_option_no_throw(name);
    if (opt == nullptr || opt->get_delimiter() == '\0') continue;
    if (eq == std::string::npos && i + 1 >= argc) continue;  // CLI11 says the value is missing
    const std::string value = eq == std::string::npos ? std::string(argv[i + 1]) : arg.substr(eq + 1);
    const char d = opt->get_delimiter();
    const std::string dd(2, d);
    if (value.empty() || value.front() == d || value.back() == d || value.find(dd) != std::string::npos) {
      return name + ": an empty item in \"" + value + "\"";
    }
  }
  return {};
}

/// "PROGRAM: " before the first line of a parse error (docs/cli.md: every error line names
/// the program), PROGRAM the name argv[0] ends with.
std::string with_program(int argc, const char* const* argv, const std::string& err) {
  if (err.empty() || argc < 1 || argv[0] == nullptr) return err;
  std::string name = argv[0];
  if (const std::size_t slash = name.rfind('/'); slash != std::string::npos) name.erase(0, slash + 1);
  if (name.empty() || err.rfind(name + ": ", 0) == 0) return err;
  return name + ": " + err;
}

}  // namespace

CliParse parse_cli(CLI::App& app, int argc, const char* const* argv) {
  CliParse p;
  if (std::string empty = empty_list_item(app, argc, argv); !empty.empty()) {
    return cli_error(static_cast<int>(CLI::ExitCodes::ValidationError),
                     with_program(argc, argv, empty + "\nRun with --help for more information."));
  }
  try {
    app.parse(argc, argv);
    p.run = true;
  } catch (const CLI::ParseError& e) {
    std::ostringstream out;
    std::ostringstream err;
    // A missing required flag beside an unknown one: the unknown one is what the user typed
    // wrong (windhover-faultproxy --bogus used to be told only about --fc-iface).
    const auto* required = dynamic_cast<const CLI::RequiredError*>(&e);
    std::vector<std::string> extras = required != nullptr ? app.remaining() : std::vector<std::string>{};
    if (!extras.empty()) {
      p.exit_code = app.exit(CLI::ExtrasError(extras), out, err);
    } else {
      p.exit_code = app.exit(e, out, err);
    }
    p.out = out.str();
    p.err = with_program(argc, argv, err.str());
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
