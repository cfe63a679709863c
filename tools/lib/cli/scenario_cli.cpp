#include "tools/lib/cli/scenario_cli.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <sstream>
#include <vector>

#include "tools/lib/scenario/names.hpp"
#include "tools/lib/scenario/scenario_file.hpp"
#include "tools/lib/cli/fault_cli.hpp"
#include "tools/lib/cli/input_file_error.hpp"
#include "tools/lib/cli/sensor_gate.hpp"

namespace windhover::tools {

void add_scenario_flags(CLI::App& app, ScenarioFlags& f) {
  app.add_option("--scenario", f.scenario_file,
                 "scenario file (TOML, docs/scenario-format.md); the flags below override it")
      ->check(file_name())
      ->check([&f](const std::string& path) {
        try {
          f.from_file = load_scenario_file(path).scenario;
        } catch (const ScenarioFileError& e) {
          // A bad file is bad input (exit 2, docs/cli.md), not a refused command line.
          throw InputFileError("--scenario " + std::string(e.what()));
        }
        if (const std::string why = sensor_profile_refusal(f.from_file->sensors.profile, f.sensor_flight);
            !why.empty()) {
          throw InputFileError("--scenario " + path + ": [sensors] " + why);
        }
        return std::string();
      });
  std::vector<std::string> trajectory_names;
  for (trajectory::Kind k : trajectory::kAllKinds) trajectory_names.emplace_back(trajectory::name(k));
  app.add_option("--trajectory", f.trajectory, "reference trajectory, eqs. (25)-(30)")
      ->check(CLI::IsMember(trajectory_names))
      ->capture_default_str();
  app.add_option("--payload", f.payload, "payload profile: none, step (34), sine (35)")
      ->check(CLI::IsMember(command_line_names(sitl::kPayloadProfiles)))
      ->capture_default_str();
  app.add_option("--wind", f.wind,
                 "wind profile: none, step (4 s onset, 10 dB noise), sine (44); see docs/model.md")
      ->check(CLI::IsMember(command_line_names(sitl::kWindProfiles)))
      ->capture_default_str();
  std::string estimators;
  for (const estimation::ModeInfo& m : estimation::kModes) {
    estimators += (estimators.empty() ? "" : ", ") + std::string(m.name) + " (" + std::string(m.summary) + ")";
  }
  app.add_option("--estimator", f.estimator, estimators + "; docs/estimators.md")
      ->check(CLI::IsMember(names_of(estimation::kModeNames)))
      ->capture_default_str();
  app.add_option("--esc", f.esc,
                 "ESC model: reversible (the paper's unconstrained u1..u4) or forward-only")
      ->check(CLI::IsMember({"reversible", "forward-only"}))
      ->capture_default_str();
  app.add_option("--seed", f.seed, "seed of the stochastic models (the wind noise)")
      ->transform(whole_number(0, UINT64_MAX))
      ->capture_default_str();
  app.add_option("--duration", f.duration_s, "flight time [s]")
      ->check(finite_range(0.01, 3600.0))
      ->capture_default_str();
  app.add_option("--mass-handover", f.mass_handover,
                 "on (the default): the Z integrator is handed over bumplessly when the mass "
                 "estimate's source changes (the nominal mass <-> a trained network), for a "
                 "vehicle whose mass is not known exactly; off: the paper's law as printed")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  std::string bootstraps;
  for (const estimation::BootstrapInfo& b : estimation::kBootstraps) {
    bootstraps += (bootstraps.empty() ? "" : "; ") + std::string(b.name) + ": " + std::string(b.summary);
  }
  app.add_option("--bootstrap", f.bootstrap,
                 "--estimator neuro: what supplies the estimates while the networks collect and train: " +
                     bootstraps + " (default " + std::string(estimation::name(estimation::kDefaultBootstrap)) +
                     "; docs/estimators.md)")
      ->check(CLI::IsMember(names_of(estimation::kBootstrapNames)))
      ->capture_default_str();
  std::string schedules;
  for (const estimation::ScheduleInfo& s : estimation::kSchedules) {
    schedules += (schedules.empty() ? "" : "; ") + std::string(s.name) + ": " + std::string(s.summary);
  }
  app.add_option("--schedule", f.schedule,
                 "how the neural estimators' learning is cut into each period's work: " + schedules +
                     "; docs/timing.md")
      ->check(CLI::IsMember(names_of(estimation::kScheduleNames)))
      ->capture_default_str();
  add_sensors_flag(app, f.sensors, &f.sensor_flight);
  add_fault_flag(app, f.faults, "replaces a scenario file's faults");
  for (const char* flag : {"--trajectory", "--payload", "--wind", "--estimator", "--esc", "--seed", "--duration",
                           "--mass-handover", "--bootstrap", "--schedule", "--sensors", "--fault"}) {
    f.options[flag] = app.get_option(flag);
  }
  add_plant_flags(app, f.plant_scale);
  // The faults against the flight's sensors, once every flag is in (a scenario file's profile
  // with --fault, or --sensors with a file's faults): sitl::sensor_fault_refusal.
  app.parse_complete_callback([&f] {
    const Scenario sc = to_scenario(f);
    if (const std::string why = sitl::sensor_fault_refusal(sc.faults, sc.sensors); !why.empty()) {
      throw CLI::ValidationError("--fault", why);
    }
  });
  for (const char* flag : {"--plant-mass-scale", "--plant-inertia-scale", "--plant-thrust-scale",
                           "--plant-drag-scale", "--plant-arm-scale"}) {
    f.options[flag] = app.get_option(flag);
  }
}

void add_sensors_flag(CLI::App& app, std::string& profile, const SensorFlight* how) {
  std::vector<std::string> names;
  std::string help = "the plant's sensors (docs/model.md, \"Sensors\"):";
  for (const sitl::SensorProfileName& p : sitl::kSensorProfiles) {
    names.emplace_back(p.name);
    help += " " + std::string(p.name) + " (" + std::string(p.summary) + ")";
  }
  app.add_option("--sensors", profile, help + "; mocap and gnss fly on the onboard EKF, in process only (docs/estimator.md)")
      ->check(CLI::IsMember(names))
      ->check(CLI::Validator(
          [how](std::string& name) {
            return sensor_profile_refusal(*sitl::sensor_profile_from_name(name),
                                          how != nullptr ? *how : SensorFlight::kLockstep);
          },
          "", "sensor profile"))
      ->capture_default_str();
}

void add_plant_flags(CLI::App& app, sitl::AirframeScale& s) {
  const auto factor = [&](const char* name, double& v, const char* what) {
    app.add_option(name, v,
                   std::string("true plant: ") + what +
                       " times this factor; the firmware still believes its own value")
        ->check(finite_range(0.05, 20.0))
        ->capture_default_str();
  };
  factor("--plant-mass-scale", s.mass, "mass m (without payload)");
  factor("--plant-inertia-scale", s.inertia, "moments of inertia Ix, Iy, Iz");
  factor("--plant-thrust-scale", s.thrust, "rotor thrust coefficient b");
  factor("--plant-drag-scale", s.drag, "rotor drag coefficient d");
  factor("--plant-arm-scale", s.arm, "arm length l");
}

Scenario to_scenario(const ScenarioFlags& f) {
  Scenario sc = f.from_file.value_or(Scenario{});
  // Without a file every flag applies (its default included); with one, only the flags given.
  auto given = [&f](const char* flag) {
    if (!f.from_file) return true;
    const auto it = f.options.find(flag);
    return it != f.options.end() && it->second->count() > 0;
  };
  // add_scenario_flags admits only names these lookups know.
  if (given("--trajectory")) sc.trajectory = trajectory::from_name(f.trajectory).value_or(sc.trajectory.kind);
  if (given("--payload")) sc.payload = sitl::payload_from_name(f.payload).value_or(sc.payload.profile);
  if (given("--wind")) sc.wind = sitl::wind_from_name(f.wind).value_or(sc.wind.profile);
  if (given("--estimator")) sc.estimator = estimation::mode_from_name(f.estimator).value_or(sc.estimator);
  if (given("--esc")) set_reversible_escs(sc, f.esc == "reversible");
  if (given("--seed")) sc.seed = f.seed;
  if (given("--duration")) sc.duration_s = f.duration_s;
  if (given("--mass-handover")) sc.estimator_settings.mass_handover = f.mass_handover == "on";
  if (given("--bootstrap")) {
    sc.estimator_settings.bootstrap =
        estimation::bootstrap_from_name(f.bootstrap).value_or(sc.estimator_settings.bootstrap);
  }
  // A profile other than the file's replaces its sensors with that profile's defaults.
  if (given("--sensors")) {
    const sitl::SensorProfile p = sitl::sensor_profile_from_name(f.sensors).value_or(sc.sensors.profile);
    if (!f.from_file || p != sc.sensors.profile) sc.sensors = sitl::sensor_profile_params(p);
  }
  if (given("--schedule")) sc.estimator_settings.schedule = estimation::schedule_from_name(f.schedule);
  if (given("--fault")) {
    sc.faults = to_fault_specs(f.faults);
  }
  // The scale flags act on the plant the file describes (the paper's by default).
  const bool scaled = given("--plant-mass-scale") || given("--plant-inertia-scale") ||
                      given("--plant-thrust-scale") || given("--plant-drag-scale") ||
                      given("--plant-arm-scale");
  if (scaled) sc.plant = sitl::scaled(sc.plant, f.plant_scale);
  return sc;
}

}  // namespace windhover::tools
