#include "tools/lib/cli/fault_cli.hpp"

#include <CLI/CLI.hpp>

namespace windhover::tools {

CLI::Option* add_fault_flag(CLI::App& app, std::vector<std::string>& specs, const std::string& what_for) {
  return app
      .add_option("--fault", specs,
                  "inject a fault, repeatable: " + sitl::fault_kinds_syntax() +
                      ", each optionally @START-END [s] (e.g. drop:0.1@0-15, burst@5-5.2); seeded by --seed; " +
                      what_for + "; see docs/faults.md")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(CLI::Validator(
          [](std::string& spec) {
            std::string error;
            return sitl::parse_fault_spec(spec, error) ? std::string{} : error;
          },
          "SPEC", "fault spec"));
}

std::vector<sitl::FaultSpec> to_fault_specs(const std::vector<std::string>& specs) {
  std::vector<sitl::FaultSpec> out;
  for (const std::string& spec : specs) {
    std::string error;
    if (auto parsed = sitl::parse_fault_spec(spec, error)) out.push_back(*parsed);
  }
  return out;
}

}  // namespace windhover::tools
