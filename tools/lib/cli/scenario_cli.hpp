// The scenario flags every flying program takes (windhover-sim, windhover-plant): one
// definition, so the same flags mean the same flight everywhere.
#pragma once

#include "tools/lib/cli/cli_fwd.hpp"

#include <cstdint>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tools/lib/cli/checks.hpp"
#include "tools/lib/cli/sensor_gate.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools {

struct ScenarioFlags {
  std::string trajectory = "helical-lemniscate";
  std::string payload = "step";
  std::string wind = "none";
  std::string estimator = "nominal";
  std::string esc = "reversible";
  std::uint64_t seed = 1;
  double duration_s = 15.0;
  std::string mass_handover = "on";
  std::string bootstrap{estimation::name(estimation::kDefaultBootstrap)};
  std::string sensors = "ideal";       ///< --sensors PROFILE (sitl/sensors/sensor_params.hpp)
  std::string schedule{estimation::kDefaultSchedule.name};
  std::string scenario_file;            ///< --scenario FILE (docs/scenario-format.md)
  std::optional<Scenario> from_file{};  ///< the file's flight, read while parsing the flags
  /// To tell given flags from defaults: options of the CLI::App given to add_scenario_flags,
  /// which must outlive every to_scenario() of these flags.
  std::map<std::string, const CLI::Option*> options{};
  sitl::AirframeScale plant_scale{};  ///< the true plant against the firmware's belief
  std::vector<std::string> faults;  ///< --fault SPEC, repeatable (sitl/fault_spec.hpp)
  /// How the program flies (sensor_gate.hpp): set before parsing; kOther refuses real sensors.
  SensorFlight sensor_flight = SensorFlight::kLockstep;
};

/// --plant-mass-scale --plant-inertia-scale --plant-thrust-scale --plant-drag-scale
/// --plant-arm-scale: factors on the true plant's airframe (default 1: the believed vehicle's).
void add_plant_flags(CLI::App& app, sitl::AirframeScale& scale);

/// --sensors PROFILE: the plant's sensor models, refused while sensor_gate.hpp says so.
/// how: read when the flags are parsed (null: in process).
void add_sensors_flag(CLI::App& app, std::string& profile, const SensorFlight* how = nullptr);

/// Adds --scenario --trajectory --payload --wind --estimator --esc --seed --duration
/// --mass-handover --bootstrap --schedule --sensors --fault and
/// the plant flags to app, with checks that admit only valid values (CLI11 reports the rest and
/// exits non-zero). A bad scenario file is reported the same way, naming the file, line and key.
void add_scenario_flags(CLI::App& app, ScenarioFlags& flags);

/// The scenario of parsed (hence valid) flags: the scenario file's if one was given, with every
/// flag given on the command line overriding it.
Scenario to_scenario(const ScenarioFlags& flags);

}  // namespace windhover::tools
