// The --fault SPEC flag (repeatable, sitl/fault_spec.hpp): one definition for the flying
// programs (tools/lib/cli/scenario_cli.cpp) and windhover-faultproxy, so a SPEC means the same and
// a bad one is refused with the same words everywhere.
#pragma once

#include "tools/lib/cli/cli_fwd.hpp"

#include <string>
#include <vector>

#include "sitl/fault_spec.hpp"

namespace windhover::tools {

/// Adds --fault SPEC (repeatable) to app, checked by sitl::parse_fault_spec; what_for ends the
/// help text (e.g. where the faults act).
CLI::Option* add_fault_flag(CLI::App& app, std::vector<std::string>& specs, const std::string& what_for);

/// The parsed specs of flags add_fault_flag accepted (hence valid), in order.
std::vector<sitl::FaultSpec> to_fault_specs(const std::vector<std::string>& specs);

}  // namespace windhover::tools
