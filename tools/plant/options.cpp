#include "tools/plant/options.hpp"

#include <CLI/CLI.hpp>

#include "tools/lib/canproc/process_flags.hpp"
#include "tools/lib/cli/checks.hpp"

#include "tools/lib/cli/scenario_cli.hpp"

namespace windhover::tools {

CliParse parse_plant_options(int argc, const char* const* argv, PlantOptions& s) {
  CLI::App app{"windhover-plant: the simulated quadrotor as a CAN node (SocketCAN). Takes the "
               "same scenario flags as windhover-sim and prints the same summary; start "
               "windhover-fc with the same flags on the same interface."};
  ScenarioFlags sflags;
  sflags.sensor_flight = SensorFlight::kOther;  // real sensors fly in process only (sensor_gate.hpp)
  add_scenario_flags(app, sflags);
  add_process_flags(app, s.proc);
  app.add_option("--start-timeout", s.drive.start_timeout_s,
                 "exit 1 when no flight controller answers the first snapshot within S seconds")
      ->check(finite_range(0.01, 86400.0))
      ->capture_default_str();
  app.add_option("--step-timeout-ms", s.drive.step_timeout_ms,
                 "lockstep: longest wait for a tick's rotor command before the flight controller "
                 "is declared lost [ms]")
      ->check(finite_range(1.0, 600000.0))
      ->capture_default_str();
  app.add_option("--start-repeat-ms", s.drive.start_repeat_ms,
                 "lockstep: re-publish the first snapshot this often until the fc answers [ms]")
      ->check(finite_range(1.0, 60000.0))
      ->capture_default_str();
  app.add_option("--window-us", s.drive.window_us,
                 "realtime: commands received up to this long after a tick's publish apply to it [us]")
      ->transform(int_range(100, 9900))
      ->capture_default_str();
  app.add_option("--late-us", s.drive.late_us,
                 "realtime: a wake-up more than this after its deadline counts as late [us]")
      ->transform(int_range(1, 1000000))
      ->capture_default_str();
  app.add_option("--linger-ms", s.linger_ms,
                 "after the last tick, keep reading until the bus is quiet this long (for --log) [ms]")
      ->check(finite_range(0.0, 2000.0))
      ->capture_default_str();
  app.add_option("--rt-priority", s.rt_priority,
                 "realtime: run under SCHED_FIFO with this priority (1-99; 0 = normal scheduling)")
      ->transform(int_range(0, 99))
      ->capture_default_str();
  for (const char* flag : {"--log"}) app.get_option(flag)->check(file_name());
  CliParse p = parse_cli(app, argc, argv);
  if (p.run) s.scenario = to_scenario(sflags);
  s.proc.inputs = {{"--scenario", sflags.scenario_file}};
  return p;
}

}  // namespace windhover::tools
