// The scenario flags every flying program takes (windhover-sim, windhover-plant): one
// definition, so the same flags mean the same flight everywhere.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tools/runner/scenario.hpp"

namespace windhover::tools {

struct ScenarioFlags {
  std::string trajectory = "helical-lemniscate";
  std::string payload = "step";
  std::string wind = "none";
  std::string estimator = "nominal";
  std::string esc = "reversible";
  std::uint64_t seed = 1;
  double duration_s = 15.0;
  std::string mass_handover = "off";
  std::string scenario_file;            ///< --scenario FILE (docs/scenario-format.md)
  std::optional<Scenario> from_file{};  ///< the file's flight, read while parsing the flags
  /// To tell given flags from defaults: options of the CLI::App given to add_scenario_flags,
  /// which must outlive every to_scenario() of these flags.
  std::map<std::string, const CLI::Option*> options{};
  sitl::AirframeScale plant_scale{};  ///< the true plant against the firmware's belief
  std::vector<std::string> faults;  ///< --fault SPEC, repeatable (sitl/fault_spec.hpp)
};

/// A CLI11 check for a finite number in [lo, hi]: "not a number" for text that is none (NaN
/// included), "not in [lo, hi]" for one outside (infinities included).
CLI::Validator finite_range(double lo, double hi);

/// A CLI11 transform (it rewrites the text in decimal) for a whole number in [lo, hi] written in decimal digits: "not a whole
/// number" for anything else ("-1", "1e99", "0x10"), "not in [lo, hi]" for one outside (CLI11
/// alone would wrap "-1" to 2^64-1, clamp too large values and read "010" as octal).
CLI::Validator whole_number(std::uint64_t lo, std::uint64_t hi);

/// A CLI11 check for a file name flag: refuses the empty string (which would otherwise mean "no
/// file" and silently skip the output or input the user asked for).
CLI::Validator file_name();

/// --plant-mass-scale --plant-inertia-scale --plant-thrust-scale --plant-drag-scale
/// --plant-arm-scale: factors on the true plant's airframe (default 1: the believed vehicle's).
void add_plant_flags(CLI::App& app, sitl::AirframeScale& scale);

/// Adds --scenario --trajectory --payload --wind --estimator --esc --seed --duration --fault and
/// the plant flags to app, with checks that admit only valid values (CLI11 reports the rest and
/// exits non-zero). A bad scenario file is reported the same way, naming the file, line and key.
void add_scenario_flags(CLI::App& app, ScenarioFlags& flags);

/// The scenario of parsed (hence valid) flags: the scenario file's if one was given, with every
/// flag given on the command line overriding it.
Scenario to_scenario(const ScenarioFlags& flags);

}  // namespace windhover::tools
