// windhover-plant: the simulated vehicle as its own process on a SocketCAN interface. It builds
// the same PlantRig and PlantNode as windhover-sim (same flags, same physics), publishes the
// sensor and truth frames of each tick, feeds the RawCommands it receives to the ESC bank and
// integrates. The ESCs stop the motors 200 ms after the last command, so the plant keeps
// flying (falling) on its own when the flight controller dies.
//
// Flags, wiring and the summary; when to publish, apply and integrate (lockstep or realtime) is
// PlantDriver's (tools/lib/canproc/plant_driver.hpp), the port, log and process set-up
// open_process_bus's.

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "hal/mem/sim_clock.hpp"
#include "sitl/plant_node.hpp"
#include "tools/lib/io/output_file.hpp"
#include "tools/lib/canproc/bus_setup.hpp"
#include "tools/lib/canproc/fault_link.hpp"
#include "tools/lib/canproc/plant_driver.hpp"
#include "tools/lib/canproc/socket_process.hpp"
#include "tools/plant/options.hpp"
#include "tools/lib/runner/plant_rig.hpp"
#include "tools/lib/runner/summary.hpp"

namespace wt = windhover::tools;

namespace {

constexpr const char* kProgram = "windhover-plant";
constexpr int kExitNoFc = 1;
constexpr int kExitSetup = 2;
}  // namespace

int main(int argc, char** argv) {
  wt::PlantOptions s;
  if (const wt::CliParse p = wt::parse_plant_options(argc, argv, s); !p.run) return wt::finish(p);
  const wt::Scenario& scenario = s.scenario;
  const bool realtime = s.proc.process_mode() == wt::ProcessMode::kRealtime;
  wt::ProcessBus bus;
  if (!wt::open_process_bus(kProgram, s.proc, wt::plant_filters(!s.proc.log_path.empty()),
                            s.rt_priority, bus)) {
    return kExitSetup;
  }
  const windhover::hal::socketcan::SocketCanPort& port = *bus.port;
  wt::SocketEnv env(*bus.port);
  wt::BusErrorReporter errors(kProgram, s.proc.iface);
  windhover::hal::SimClock sim_clock;
  wt::PlantDriver driver(*bus.port, env, &errors, kProgram, realtime ? nullptr : &sim_clock);
  wt::PlantRig rig(scenario);
  // --fault: on the rotor commands this process receives (windhover-fc faults the sensor frames).
  wt::FaultLink faults(driver.port(), scenario.faults, scenario.seed,
                       realtime ? &env.clock() : static_cast<const windhover::hal::Clock*>(&sim_clock),
                       windhover::sitl::LinkDirection::kToFlightController);
  driver.set_flight_time_listener(&faults);
  windhover::sitl::PlantNode node(rig.plant(), faults.port(), /*publish_truth=*/true);
  wt::PlantFlight flight(scenario, rig.plant(), node);

  nlohmann::json j = wt::scenario_json(scenario);
  j["program"] = kProgram;
  j["iface"] = s.proc.iface;
  j["mode"] = s.proc.mode;
  wt::PlantOutcome outcome;
  const std::uint64_t started_us = env.now_us();
  if (realtime) {
    wt::PlantRealtimeStats st(s.drive.late_us);
    outcome = driver.run_realtime(s.drive, flight, st);
    j["realtime"] = {{"publish", st.publish.json()},
                     {"command_window", st.window.json()},
                     {"window_us", s.drive.window_us},
                     {"stale_ticks", st.stale_ticks},
                     {"preflight_publishes", st.preflight_publishes}};
  } else {
    wt::PlantLockstepStats st;
    outcome = driver.run_lockstep(s.drive, flight, sim_clock, st);
    j["lockstep"] = {{"command_timeouts", st.command_timeouts},
                     {"step_timeout_ms", s.drive.step_timeout_ms},
                     {"ticks_without_command", st.ticks_without_command},
                     {"preflight_publishes", st.preflight_publishes},
                     {"final_answers", st.final_answers},
                     {"fc_returns", st.fc_returns},
                     {"tick_done_frames", driver.watch().tick_done}};
  }
  // Wall time of the flight itself (pre-flight wait included), before lingering for the log.
  const double wall_s = static_cast<double>(env.now_us() - started_us) / 1e6;
  if (outcome == wt::PlantOutcome::kFlown) driver.linger(std::llround(s.linger_ms * 1000.0));
  const bool log_ok = bus.close_log(kProgram, s.proc);

  const wt::Metrics m = flight.metrics.result();
  j.update(wt::metrics_json(m));
  j["outcome"] = wt::to_string(outcome);
  j["ticks"] = flight.ticks;
  j["wall_s"] = wall_s;
  const auto& pc = node.counters();
  j["counters"] = {{"snapshots_sent", pc.snapshots_sent},
                   {"sensor_clipped_fields", pc.clipped_fields},
                   {"esc_commands", pc.commands},
                   {"bad_commands", pc.bad_commands},
                   {"stale_commands", pc.stale_commands},
                   {"foreign_frames", pc.foreign_frames},
                   {"send_failures", pc.send_failures},
                   {"queue_overflows", driver.port().overflows()}};
  j["ground"] = wt::ground_json(rig.plant().ground());
  j["esc"] = flight.esc_json(realtime ? "monotonic" : "simulated");
  j["fc_heartbeat"] = driver.heartbeat_json();
  j["port"] = wt::port_json(port.stats());
  if (!scenario.faults.empty()) j["fault_counters"] = wt::faults_json(faults.counters());
  if (bus.log) j["log_lines"] = bus.log->lines();

  if (s.proc.json) {
    std::printf("%s\n", j.dump().c_str());
  } else {
    wt::print_metrics_table(stdout, kProgram, scenario, m);
    std::printf("  %s mode on %s: %s in %.2f s wall; %llu commands applied, ESC timeouts %llu, "
                "bus errors %llu\n",
                s.proc.mode.c_str(), s.proc.iface.c_str(), wt::to_string(outcome), wall_s,
                static_cast<unsigned long long>(pc.commands),
                static_cast<unsigned long long>(node.escs().timeouts()),
                static_cast<unsigned long long>(port.stats().error_frames));
    if (realtime) {
      std::printf("  late ticks %llu (> %llu us), worst lateness %llu us, stale commands %llu\n",
                  j["realtime"]["publish"]["late_ticks"].get<unsigned long long>(),
                  static_cast<unsigned long long>(s.drive.late_us),
                  j["realtime"]["publish"]["worst_lateness_us"].get<unsigned long long>(),
                  j["realtime"]["stale_ticks"].get<unsigned long long>());
    } else {
      std::printf("  command timeouts %llu (%.0f ms each)\n",
                  j["lockstep"]["command_timeouts"].get<unsigned long long>(), s.drive.step_timeout_ms);
    }
  }
  if (!log_ok) return kExitSetup;
  if (!wt::stdout_ok(kProgram)) return kExitSetup;
  switch (outcome) {
    case wt::PlantOutcome::kFlown:
    case wt::PlantOutcome::kSignal:
      return 0;
    case wt::PlantOutcome::kNoFc:
      std::fprintf(stderr, "%s: no flight controller answered on %s within %.1f s (start windhover-fc)\n",
                   kProgram, s.proc.iface.c_str(), s.drive.start_timeout_s);
      return kExitNoFc;
    case wt::PlantOutcome::kPortError:
      std::fprintf(stderr, "%s: CAN socket error on %s (%s)\n", kProgram, s.proc.iface.c_str(),
                   std::strerror(port.stats().last_errno));
      return kExitSetup;
  }
  return 0;
}
