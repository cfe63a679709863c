// windhover-fc: the flight firmware's host build. FlightTask, unchanged, on the SocketCAN
// backend: it reads the plant's sensor frames from a CAN interface and sends DroneCAN
// RawCommands and NodeStatus back.
//
// Flags, wiring and the summary; when to step (lockstep or realtime) is FcDriver's
// (tools/lib/canproc/fc_driver.hpp), the port, log and process set-up open_process_bus's.

#include <cstdio>
#include <cstring>
#include <optional>
#include <string>

#include "firmware/app/flight_task.hpp"
#include "tools/lib/io/output_file.hpp"
#include "tools/lib/canproc/bus_setup.hpp"
#include "tools/lib/canproc/fc_driver.hpp"
#include "tools/lib/canproc/process_summary.hpp"
#include "tools/lib/canproc/socket_process.hpp"
#include "tools/fc/options.hpp"
#include "tools/lib/io/weights_file.hpp"
#include "tools/lib/scenario/scenario.hpp"
#include "tools/lib/canproc/fault_link.hpp"

namespace wt = windhover::tools;
using windhover::app::FlightTask;

namespace {

constexpr const char* kProgram = "windhover-fc";
constexpr int kExitSetup = 2;       // bad interface, unwritable log
constexpr int kExitNoPlant = 1;     // no sensor snapshot within --start-timeout

}  // namespace

int main(int argc, char** argv) {
  wt::FcOptions s;
  if (const wt::CliParse p = wt::parse_fc_options(argc, argv, s); !p.run) return wt::finish(p);
  const wt::Scenario& scenario = s.scenario;
  // A bad weights file means no flight: checked before the bus is touched.
  wt::EstimatorWeights weights;
  if (!s.weights_path.empty()) {
    std::string error;
    if (scenario.estimator != windhover::estimation::Mode::kNeuro) {
      std::fprintf(stderr, "%s: --weights needs --estimator neuro\n", kProgram);
      return kExitSetup;
    }
    if (!wt::read_weights_file(s.weights_path, weights, error)) {
      std::fprintf(stderr, "%s: --weights %s\n", kProgram, error.c_str());
      return kExitSetup;
    }
  }
  const windhover::app::FlightConfig cfg = wt::flight_config(scenario);
  wt::ProcessBus bus;
  if (!wt::open_process_bus(kProgram, s.proc,
                            wt::flight_controller_filters(cfg.node_id, !s.proc.log_path.empty(),
                                                          scenario.sensors.any()),
                            s.rt_priority, bus)) {
    return kExitSetup;
  }
  const windhover::hal::socketcan::SocketCanPort& port = *bus.port;
  const bool realtime = s.proc.process_mode() == wt::ProcessMode::kRealtime;
  wt::SocketEnv env(*bus.port);
  wt::BusErrorReporter errors(kProgram, s.proc.iface);
  wt::FcDriver driver(*bus.port, env, &errors);
  // The driver's watcher sees the frames as they arrived; the flight task sees them through
  // the faults (--fault).
  wt::FaultLink faults(driver.port(), scenario.faults, scenario.seed, realtime ? &env.clock() : nullptr,
                       windhover::sitl::LinkDirection::kToPlant);
  driver.set_flight_time_listener(&faults);
  FlightTask fc(cfg, faults.port());
  if (!s.weights_path.empty()) {
    std::string error;
    if (!wt::apply_weights(weights, fc.estimator().bank(), error)) {
      std::fprintf(stderr, "%s: --weights %s: %s\n", kProgram, s.weights_path.c_str(), error.c_str());
      return kExitSetup;
    }
  }
  std::fprintf(stderr, "%s: ready on %s (%s mode), waiting for the plant's sensor frames\n",
               kProgram, s.proc.iface.c_str(), s.proc.mode.c_str());
  std::fflush(stderr);

  wt::FcSummary sum;
  sum.program = kProgram;
  sum.proc = &s.proc;
  wt::FcExit why;
  std::optional<wt::FcRealtimeResult> rt;
  if (realtime) {
    rt.emplace(s.drive.late_us);
    why = driver.run_realtime(s.drive, fc, *rt);
    sum.steps = rt->steps;
    sum.lateness = &rt->lateness;
    sum.overruns = rt->overruns;
    sum.phase_us = s.drive.phase_us;
    sum.late_us = s.drive.late_us;
  } else {
    // Real sensors: the truth pair closes a tick and SIM_TICK_DONE answers it (fc_driver.hpp).
    s.drive.real_sensors = scenario.sensors.any();
    wt::FcLockstepResult ls;
    why = driver.run_lockstep(s.drive, fc, ls);
    sum.steps = ls.steps;
    sum.truth_grace_expired = ls.truth_grace_expired;
    sum.truth_only_steps = ls.truth_only_steps;
  }
  const bool log_ok = bus.close_log(kProgram, s.proc);
  sum.exit = wt::to_string(why);
  sum.flight = fc.counters();
  sum.failsafe = &fc.guard().failsafe();
  sum.guard = fc.guard().counters();
  sum.faults = &scenario.faults;
  sum.fault_counters = faults.counters();
  sum.port = port.stats();
  sum.queue_overflows = driver.port().overflows();
  if (bus.log) sum.log_lines = bus.log->lines();
  wt::print_fc_summary(stdout, sum);
  if (!log_ok) return kExitSetup;
  if (!wt::stdout_ok(kProgram)) return kExitSetup;
  if (why == wt::FcExit::kNoPlant) {
    std::fprintf(stderr, "%s: no sensor snapshot on %s within %.1f s (is windhover-plant running?)\n",
                 kProgram, s.proc.iface.c_str(), s.drive.start_timeout_s);
    return kExitNoPlant;
  }
  if (why == wt::FcExit::kPortError) {
    std::fprintf(stderr, "%s: CAN socket error on %s (%s)\n", kProgram, s.proc.iface.c_str(),
                 std::strerror(port.stats().last_errno));
    return kExitSetup;
  }
  return 0;
}
