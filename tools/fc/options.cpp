#include "tools/fc/options.hpp"

#include <CLI/CLI.hpp>

#include "tools/lib/canproc/process_flags.hpp"
#include "tools/lib/cli/checks.hpp"

#include "tools/lib/cli/scenario_cli.hpp"

namespace windhover::tools {

CliParse parse_fc_options(int argc, const char* const* argv, FcOptions& s) {
  CLI::App app{"windhover-fc: the flight firmware (FlightTask) on a SocketCAN interface. Start it, "
               "then windhover-plant with the same scenario flags. It uses --trajectory, "
               "--estimator, --esc and --seed (the networks' initial weights); the other scenario "
               "flags are accepted so one flag set can be given to both processes."};
  ScenarioFlags sflags;
  sflags.sensor_flight = SensorFlight::kOther;  // real sensors fly in process only (sensor_gate.hpp)
  add_scenario_flags(app, sflags);
  add_process_flags(app, s.proc);
  app.add_option("--start-timeout", s.drive.start_timeout_s,
                 "give up (exit 1) when no sensor snapshot arrives within S seconds; 0 waits forever")
      ->check(finite_range(0.0, 86400.0))
      ->capture_default_str();
  app.add_option("--idle-exit", s.drive.idle_exit_s,
                 "after the flight started, exit when the bus is silent for S seconds; 0 never")
      ->check(finite_range(0.0, 86400.0))
      ->capture_default_str();
  app.add_option("--truth-grace-ms", s.drive.truth_grace_ms,
                 "lockstep: how long to wait for the truth pair after a complete snapshot [ms]")
      ->check(finite_range(0.0, 10000.0))
      ->capture_default_str();
  app.add_option("--phase-us", s.drive.phase_us,
                 "realtime: control deadline after the arrival of the plant's snapshot [us]")
      ->transform(int_range(0, 9000))
      ->capture_default_str();
  app.add_option("--late-us", s.drive.late_us,
                 "realtime: a tick that wakes more than this after its deadline counts as late [us]")
      ->transform(int_range(1, 1000000))
      ->capture_default_str();
  app.add_option("--rt-priority", s.rt_priority,
                 "realtime: run under SCHED_FIFO with this priority (1-99; 0 = normal scheduling)")
      ->transform(int_range(0, 99))
      ->capture_default_str();
  app.add_option("--weights", s.weights_path,
                 "start the neuro estimators from this weights file (windhover-train or "
                 "windhover-sim --save-weights): ready at the first tick");
  for (const char* flag : {"--weights", "--log"}) app.get_option(flag)->check(file_name());
  CliParse p = parse_cli(app, argc, argv);
  if (p.run) s.scenario = to_scenario(sflags);
  s.proc.inputs = {{"--scenario", sflags.scenario_file}, {"--weights", s.weights_path}};
  return p;
}

}  // namespace windhover::tools
