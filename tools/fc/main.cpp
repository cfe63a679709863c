// windhover-fc: the flight firmware's host build. FlightTask, unchanged, on the SocketCAN
// backend: it reads the plant's sensor frames from a CAN interface and sends DroneCAN
// RawCommands and NodeStatus back.
//
// Flags, wiring and the summary; when to step (lockstep or realtime) is FcDriver's
// (tools/lib/canproc/fc_driver.hpp), the port, log and process set-up open_process_bus's.

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstring>
#include <string>

#include "firmware/app/flight_task.hpp"
#include "tools/lib/io/output_file.hpp"
#include "tools/lib/canproc/bus_setup.hpp"
#include "tools/lib/canproc/fc_driver.hpp"
#include "tools/lib/canproc/socket_process.hpp"
#include "tools/fc/options.hpp"
#include "tools/lib/io/weights_file.hpp"
#include "tools/lib/scenario/scenario.hpp"
#include "tools/lib/canproc/fault_link.hpp"
#include "tools/lib/runner/failsafe_summary.hpp"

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
                            wt::flight_controller_filters(cfg.node_id, !s.proc.log_path.empty()),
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

  nlohmann::json j;
  j["program"] = kProgram;
  j["iface"] = s.proc.iface;
  j["mode"] = s.proc.mode;
  wt::FcExit why;
  std::uint64_t steps = 0;
  if (realtime) {
    wt::FcRealtimeResult rt(s.drive.late_us);
    why = driver.run_realtime(s.drive, fc, rt);
    steps = rt.steps;
    j["realtime"] = rt.lateness.json();
    j["realtime"]["overruns"] = rt.overruns;
    j["realtime"]["phase_us"] = s.drive.phase_us;
  } else {
    wt::FcLockstepResult ls;
    why = driver.run_lockstep(s.drive, fc, ls);
    steps = ls.steps;
    j["lockstep"] = {{"truth_grace_expired", ls.truth_grace_expired}, {"truth_only_steps", ls.truth_only_steps}};
  }
  const bool log_ok = bus.close_log(kProgram, s.proc);
  j["exit"] = wt::to_string(why);
  j["steps"] = steps;
  j["flight"] = wt::flight_counters_json(fc.counters());
  j["failsafe"] = wt::failsafe_json(fc.guard().failsafe(), fc.guard().counters());
  if (!scenario.faults.empty()) {
    j["faults"] = wt::fault_specs_json(scenario.faults);
    j["fault_counters"] = wt::faults_json(faults.counters());
  }
  j["port"] = wt::port_json(port.stats());
  j["queue_overflows"] = driver.port().overflows();
  if (bus.log) j["log_lines"] = bus.log->lines();

  if (s.proc.json) {
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("%s: %s mode on %s, %llu control steps, exit: %s\n", kProgram,
                s.proc.mode.c_str(), s.proc.iface.c_str(), static_cast<unsigned long long>(steps),
                wt::to_string(why));
    std::printf("  snapshots %llu, missed %llu, rejected frames %llu; bus errors %llu, bus-off %llu\n",
                static_cast<unsigned long long>(fc.counters().snapshots),
                static_cast<unsigned long long>(fc.counters().missed_snapshots),
                static_cast<unsigned long long>(fc.counters().rejected_frames),
                static_cast<unsigned long long>(port.stats().error_frames),
                static_cast<unsigned long long>(port.stats().bus_off_events));
    if (realtime) {
      std::printf("  late ticks %llu (> %llu us), worst lateness %llu us, overruns %llu\n",
                  j["realtime"]["late_ticks"].get<unsigned long long>(),
                  static_cast<unsigned long long>(s.drive.late_us),
                  j["realtime"]["worst_lateness_us"].get<unsigned long long>(),
                  j["realtime"]["overruns"].get<unsigned long long>());
    }
  }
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
