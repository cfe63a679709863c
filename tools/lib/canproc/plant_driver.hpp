// The plant's side of a two-process flight (windhover-plant): when to publish a tick's sensor
// frames, when to apply the rotor commands that came back, when to integrate.
//
// lockstep: publish tick k, wait for a rotor command (with a timeout: a flight controller that
//   does not answer is declared lost, and the plant flies on, its ESCs timing out), apply it,
//   integrate; time is simulated, so a run is deterministic. Behind windhover-faultproxy the
//   tick's answer is the proxy's SIM_TICK_DONE, which the faults do not touch.
// realtime: tick k is published at S + k*Ts on the driver's clock (absolute sleeps); commands
//   that arrived by S + k*Ts + window are applied, stamped with their receive time.
//
// Port, clock and sleep come in from outside (DriverEnv), so the unit tests run every path on
// the in-memory bus with a simulated clock.
#pragma once

#include <cstdint>
#include <cstdio>

#include "hal/mem/sim_clock.hpp"
#include "sitl/plant.hpp"
#include "sitl/plant_node.hpp"
#include "tools/lib/canproc/bus_errors.hpp"
#include "tools/lib/canproc/driver_env.hpp"
#include "tools/lib/canproc/queued_port.hpp"
#include "tools/lib/canproc/rt_timing.hpp"
#include "tools/lib/runner/metrics.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools {

struct PlantDriverSettings {
  double start_timeout_s = 10.0;   ///< no flight controller within this: kNoFc
  double step_timeout_ms = 1000.0; ///< lockstep: longest wait for a tick's command
  double start_repeat_ms = 200.0;  ///< lockstep: re-publish the first snapshot this often
  std::uint64_t window_us = 6000;  ///< realtime: commands up to this after a publish apply to it
  std::uint64_t late_us = 1000;    ///< realtime: lateness threshold of a wake-up
};

enum class PlantOutcome : std::uint8_t { kFlown, kNoFc, kSignal, kPortError };
const char* to_string(PlantOutcome o) noexcept;

/// What the plant learns from the frames it reads, before the plant node drains them.
struct BusWatch {
  std::uint64_t raw_commands = 0;      ///< RawCommand frames that decode
  std::uint64_t last_command_us = 0;   ///< receive time of the last one
  std::uint64_t node_status = 0;
  std::uint32_t last_uptime_s = 0;
  std::uint8_t last_health = 0;
  std::uint8_t last_node = 0;
  std::uint64_t last_frame_us = 0;
  std::uint64_t tick_done = 0;         ///< SIM_TICK_DONE frames (a fault proxy between, lockstep)
};

struct PlantLockstepStats {
  std::uint64_t command_timeouts = 0;  ///< ticks whose command did not come within the timeout
  std::uint64_t ticks_without_command = 0;
  std::uint64_t preflight_publishes = 0;  ///< tick-0 snapshots sent before the fc answered
  std::uint64_t final_answers = 0;        ///< commands answering the last snapshot (not applied)
  std::uint64_t fc_returns = 0;           ///< times commands came back after the fc was lost
};

struct PlantRealtimeStats {
  LatenessStats publish;
  LatenessStats window;
  std::uint64_t stale_ticks = 0;  ///< no new command by the end of the tick's window
  std::uint64_t preflight_publishes = 0;
  explicit PlantRealtimeStats(std::uint64_t late_us) : publish(late_us), window(late_us) {}
};

/// The flight, tick by tick, whatever the mode: sampling, ESC application and the record of
/// when the motors stopped.
struct PlantFlight {
  PlantFlight(const Scenario& sc, sitl::Plant& p, sitl::PlantNode& n) : scenario(sc), plant(p), node(n) {}
  const Scenario& scenario;
  sitl::Plant& plant;
  sitl::PlantNode& node;
  MetricsAccumulator metrics;
  std::uint64_t ticks = 0;
  std::uint64_t last_applied_command_us = 0;  ///< on the ESCs' clock
  bool motors_stopped = false;
  std::uint64_t motors_stopped_us = 0;        ///< ESC clock time of the timeout
  std::uint64_t stop_after_last_command_us = 0;
  std::uint64_t stopped_at_tick = 0;

  void sample(std::uint64_t k);
  /// Applies what has been received, stamps on the ESCs' clock `esc_now_us`, integrates.
  void apply_and_integrate(std::uint64_t k, std::uint64_t esc_now_us, std::uint64_t command_stamp_us);
};

class PlantDriver {
 public:
  /// restamp: lockstep only, the simulated clock the ESCs see (frames are stamped with it).
  /// diag: where the driver says that the flight controller was lost or came back.
  PlantDriver(hal::CanPort& port, DriverEnv& env, BusErrorReporter* errors, const char* program,
              const hal::Clock* restamp = nullptr, std::FILE* diag = stderr) noexcept
      : q_(port, restamp), env_(env), errors_(errors), program_(program), diag_(diag) {}
  PlantDriver(const PlantDriver&) = delete;
  PlantDriver& operator=(const PlantDriver&) = delete;

  /// The port the plant node must be built on: frames pass the driver's watch first.
  [[nodiscard]] QueuedPort& port() noexcept { return q_; }
  [[nodiscard]] const BusWatch& watch() const noexcept { return w_; }

  /// clock: the simulated time of the flight, set to k Ts at tick k.
  PlantOutcome run_lockstep(const PlantDriverSettings& s, PlantFlight& f, hal::SimClock& clock,
                            PlantLockstepStats& st);
  PlantOutcome run_realtime(const PlantDriverSettings& s, PlantFlight& f, PlantRealtimeStats& st);
  /// Told the flight time (realtime: when tick 0 is); may be null (the default).
  void set_flight_time_listener(FlightTimeListener* l) noexcept { listener_ = l; }
  /// Keeps reading (so a log gets the last frames) until the bus is quiet for linger_us.
  void linger(std::int64_t linger_us);

 private:
  void on_frame(const hal::ReceivedFrame& rf) noexcept;
  void pump() noexcept;
  bool wait_for_command(std::uint64_t have, std::int64_t timeout_us, PlantOutcome& fail);
  /// The ticks the fc has answered: RawCommands, or in lockstep, once a fault proxy's
  /// SIM_TICK_DONE has been seen, those (tools/lib/canproc/tick_done.hpp).
  [[nodiscard]] std::uint64_t answers() const noexcept {
    return lockstep_ && w_.tick_done > 0 ? w_.tick_done : w_.raw_commands;
  }

  QueuedPort q_;
  DriverEnv& env_;
  BusErrorReporter* errors_;
  const char* program_;
  std::FILE* diag_;
  BusWatch w_;
  FlightTimeListener* listener_ = nullptr;
  bool lockstep_ = false;
};

}  // namespace windhover::tools
