#include "tools/faults/options.hpp"

#include <CLI/CLI.hpp>

#include "tools/lib/cli/checks.hpp"

#include "firmware/trajectory/trajectory.hpp"
#include "sitl/fault_spec.hpp"
#include "tools/lib/scenario/names.hpp"
#include "tools/lib/cli/scenario_cli.hpp"

namespace windhover::tools {

const std::vector<std::string>& default_fault_cases() {
  static const std::vector<std::string> cases = {
      "drop:0.05",           "drop:0.1",          "drop:0.2",          "burst@5-5.2",
      "burst@5-5.25",        "burst@5-5.3",       "delay:5",           "delay:15",
      "duplicate:0.2",       "reorder:0.2",       "bitflip:0.05",      "sensor-bias:z:0.5",
      "esc-link@5-5.1",      "freeze@6-15",       "burst@6-15",        "bitflip:1@6-15",
  };
  return cases;
}

CliParse parse_faults_options(int argc, const char* const* argv, FaultsOptions& o) {
  CLI::App app{"windhover-faults: the fault campaign. Flies each trajectory with each fault over "
               "a set of seeds (lockstep, seeded fault layer) and prints, per case, the tracking "
               "error against the fault-free flight, the failsafe's engagement, and a check that "
               "no non-finite or out-of-range command left the firmware."};
  o.trajectories.clear();
  for (auto k : trajectory::kAllKinds) o.trajectories.emplace_back(trajectory::name(k));
  o.faults = default_fault_cases();
  app.add_option("--trajectories", o.trajectories, "trajectories to fly, comma separated (default: all six)")
      ->delimiter(',')
      ->check(CLI::IsMember(o.trajectories));
  app.add_option("--faults", o.faults,
                 "fault cases, comma separated; each case is one fault SPEC or several joined "
                 "with '+' (e.g. drop:0.1+delay:5); see windhover-sim --help")
      ->delimiter(',')
      ->check(CLI::Validator(
          [](std::string& c) {
            std::size_t from = 0;
            for (;;) {
              const std::size_t plus = c.find('+', from);
              std::string err;
              if (!sitl::parse_fault_spec(c.substr(from, plus - from), err)) return err;
              if (plus == std::string::npos) return std::string{};
              from = plus + 1;
            }
          },
          "SPEC[+SPEC]", "fault case"));
  app.add_option("--seeds", o.seeds, "seeds 1..N (the fault layer's random draws)")
      ->transform(int_range(1, 1000))
      ->capture_default_str();
  app.add_option("--estimator", o.estimator, "nominal, neuro or oracle")
      ->check(CLI::IsMember(names_of(estimation::kModeNames)))
      ->capture_default_str();
  app.add_option("--payload", o.payload, "payload profile: none, step, sine")
      ->check(CLI::IsMember(command_line_names(sitl::kPayloadProfiles)))
      ->capture_default_str();
  // The fault layer's freeze and sensor-bias act on the snapshot frames, which real sensors do
  // not send, and its frame loss has not been studied on multi-frame transfers: refused.
  static constexpr SensorFlight kFaultCampaign = SensorFlight::kOther;
  add_sensors_flag(app, o.sensors, &kFaultCampaign);
  app.add_option("--duration", o.duration_s, "flight time [s]")
      ->check(finite_range(0.01, 3600.0))
      ->capture_default_str();
  app.add_flag("--json", o.json, "print one JSON object instead of a Markdown table");
  return parse_cli(app, argc, argv);
}

}  // namespace windhover::tools
