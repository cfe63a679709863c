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

const std::vector<std::string>& default_sensor_fault_cases(const std::string& profile) {
  // Faults from 5 s (after the payload step at 4 s) to the end of the 15 s flight, or a 5 s
  // GNSS outage; magnitudes a real part shows: a gyro bias jump of 3 deg/s, an accelerometer
  // bias jump of 0.5 m/s^2, a 5 m barometer step (a gust or a door), 0.3 gauss of interference.
  static const std::vector<std::string> mocap = {
      "imu-bias-jump:gx:0.05@5-15", "imu-bias-jump:gz:0.05@5-15", "imu-bias-jump:az:0.5@5-15",
      "gyro-stuck:x@5-15",          "gyro-stuck:z@5-15",
  };
  static const std::vector<std::string> gnss = {
      "gnss-outage@5-10",           "gnss-outage@5-15",           "baro-step:5@5-15",
      "baro-step:0.5@5-15",         "mag-interference:0.3@5-15",  "mag-interference:0.05@5-15",
      "imu-bias-jump:gx:0.05@5-15", "imu-bias-jump:gz:0.05@5-15", "imu-bias-jump:az:0.5@5-15",
      "gyro-stuck:x@5-15",          "gyro-stuck:z@5-15",
  };
  static const std::vector<std::string> none;
  if (profile == "mocap") return mocap;
  if (profile == "gnss") return gnss;
  return none;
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
  // Real sensors fly the lockstep flight as windhover-sim does; a case is checked against them
  // below (sitl::sensor_fault_refusal), and without --faults their own faults are flown.
  add_sensors_flag(app, o.sensors);
  app.add_option("--duration", o.duration_s, "flight time [s]")
      ->check(finite_range(0.01, 3600.0))
      ->capture_default_str();
  app.add_flag("--json", o.json, "print one JSON object instead of a Markdown table");
  app.parse_complete_callback([&app, &o] {
    if (o.sensors != "ideal" && app.count("--faults") == 0) o.faults = default_sensor_fault_cases(o.sensors);
    const sitl::SensorSuiteParams sensors =
        sitl::sensor_profile_params(sitl::sensor_profile_from_name(o.sensors).value_or(sitl::SensorProfile::kIdeal));
    for (const std::string& c : o.faults) {
      std::vector<sitl::FaultSpec> specs;
      std::size_t from = 0;
      for (;;) {
        const std::size_t plus = c.find('+', from);
        std::string err;
        if (auto f = sitl::parse_fault_spec(c.substr(from, plus - from), err)) specs.push_back(*f);
        if (plus == std::string::npos) break;
        from = plus + 1;
      }
      if (const std::string why = sitl::sensor_fault_refusal(specs, sensors); !why.empty()) {
        throw CLI::ValidationError("--faults", why);
      }
    }
  });
  return parse_cli(app, argc, argv);
}

}  // namespace windhover::tools
