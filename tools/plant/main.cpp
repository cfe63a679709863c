// windhover-plant: the simulated vehicle as its own process on a SocketCAN interface. It builds
// the same PlantRig and PlantNode as windhover-sim (same flags, same physics), publishes the
// sensor and truth frames of each tick, feeds the RawCommands it receives to the ESC bank and
// integrates. The ESCs stop the motors 200 ms after the last command, so the plant keeps
// flying (falling) on its own when the flight controller dies.
//
// Flags, wiring and the summary; when to publish, apply and integrate (lockstep or realtime) is
// PlantDriver's (tools/lib/canproc/plant_driver.hpp), the port, log and process set-up
// open_process_bus's.

#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>

#include "hal/mem/sim_clock.hpp"
#include "sitl/plant_node.hpp"
#include "tools/lib/io/output_file.hpp"
#include "tools/lib/canproc/bus_setup.hpp"
#include "tools/lib/canproc/fault_link.hpp"
#include "tools/lib/canproc/plant_driver.hpp"
#include "tools/lib/canproc/process_summary.hpp"
#include "tools/lib/canproc/socket_process.hpp"
#include "tools/plant/options.hpp"
#include "tools/lib/runner/plant_rig.hpp"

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

  wt::PlantSummary sum;
  sum.program = kProgram;
  sum.scenario = &scenario;
  sum.proc = &s.proc;
  wt::PlantOutcome outcome;
  std::optional<wt::PlantRealtimeStats> rt;
  wt::PlantLockstepStats ls;
  const std::uint64_t started_us = env.now_us();
  if (realtime) {
    rt.emplace(s.drive.late_us);
    outcome = driver.run_realtime(s.drive, flight, *rt);
    sum.realtime = &*rt;
    sum.window_us = s.drive.window_us;
    sum.late_us = s.drive.late_us;
  } else {
    outcome = driver.run_lockstep(s.drive, flight, sim_clock, ls);
    sum.lockstep = &ls;
    sum.step_timeout_ms = s.drive.step_timeout_ms;
    sum.tick_done_frames = driver.watch().tick_done;
  }
  // Wall time of the flight itself (pre-flight wait included), before lingering for the log.
  const double wall_s = static_cast<double>(env.now_us() - started_us) / 1e6;
  if (outcome == wt::PlantOutcome::kFlown) driver.linger(std::llround(s.linger_ms * 1000.0));
  const bool log_ok = bus.close_log(kProgram, s.proc);

  sum.metrics = flight.metrics.result();
  sum.outcome = wt::to_string(outcome);
  sum.ticks = flight.ticks;
  sum.wall_s = wall_s;
  sum.node = node.counters();
  sum.esc_timeouts = node.escs().timeouts();
  sum.queue_overflows = driver.port().overflows();
  sum.flight = &flight;
  sum.watch = &driver.watch();
  sum.port = port.stats();
  sum.ground = rig.plant().ground();
  if (!scenario.faults.empty()) sum.fault_counters = &faults.counters();
  if (bus.log) sum.log_lines = bus.log->lines();
  wt::print_plant_summary(stdout, sum);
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
