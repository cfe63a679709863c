// The flight controller's side of a two-process flight (windhover-fc): when to run a control
// step of FlightTask, given the frames that arrive on its port.
//
// lockstep: a control step runs when the tick's frame set is complete (sensor snapshot, then
//   the truth pair, or the truth grace expired), so the fc follows the plant tick by tick, as
//   fast as both can go. Once the plant has sent a truth pair, the pair also ends a tick whose
//   snapshot did not complete (frames lost, e.g. by windhover-faultproxy, which passes the
//   truth pair unfaulted): the step runs without it, as in-process.
// lockstep on real sensors (FcDriverSettings::real_sensors: --sensors mocap or gnss): there is
//   no snapshot; the plant's sensor messages of a tick are followed by its truth pair, which
//   closes the tick, and the fc answers every step with SIM_TICK_DONE (tick_done.hpp), since its
//   first step (no IMU interval yet) commands nothing: the plant waits for those, as behind
//   windhover-faultproxy. The plant must publish truth (windhover-plant always does).
// realtime: the fc arms on the first complete snapshot and then runs its own fixed-period loop
//   on an absolute clock, phase-shifted after the plant's publish.
//
// Port, clock and sleep come in from outside (DriverEnv), so the unit tests run every path on
// the in-memory bus with a simulated clock.
#pragma once

#include <cstdint>

#include "firmware/app/flight_task.hpp"
#include "firmware/can/sensor_frames.hpp"
#include "tools/lib/canproc/bus_errors.hpp"
#include "tools/lib/canproc/driver_env.hpp"
#include "tools/lib/canproc/queued_port.hpp"
#include "tools/lib/canproc/rt_timing.hpp"

namespace windhover::tools {

struct FcDriverSettings {
  double start_timeout_s = 0.0;   ///< 0: wait for the plant forever
  double idle_exit_s = 1.0;       ///< after the flight started, exit on this much silence; 0 never
  double truth_grace_ms = 20.0;   ///< lockstep: wait for the truth pair after a snapshot
  std::uint64_t phase_us = 2000;  ///< realtime: deadline after the first snapshot's arrival
  std::uint64_t late_us = 1000;   ///< realtime: lateness threshold of a tick
  bool real_sensors = false;      ///< lockstep: the truth pair closes a tick, SIM_TICK_DONE answers it
};

enum class FcExit : std::uint8_t { kIdle, kSignal, kNoPlant, kPortError };
const char* to_string(FcExit e) noexcept;

struct FcLockstepResult {
  std::uint64_t steps = 0;
  std::uint64_t truth_grace_expired = 0;  ///< steps run without the tick's truth pair
  std::uint64_t truth_only_steps = 0;     ///< steps run on the tick's truth pair, its snapshot incomplete
  std::uint64_t tick_done_failures = 0;   ///< real sensors: SIM_TICK_DONE answers the port refused
};

struct FcRealtimeResult {
  std::uint64_t steps = 0;
  std::uint64_t overruns = 0;  ///< steps that ended after the next deadline
  LatenessStats lateness;
  explicit FcRealtimeResult(std::uint64_t late_us) : lateness(late_us) {}
};

class FcDriver {
 public:
  /// errors: told about every error frame; may be null.
  FcDriver(hal::CanPort& port, DriverEnv& env, BusErrorReporter* errors) noexcept
      : q_(port), env_(env), errors_(errors) {}
  FcDriver(const FcDriver&) = delete;
  FcDriver& operator=(const FcDriver&) = delete;

  /// The port the flight task must be built on: frames pass the driver's watcher first.
  [[nodiscard]] QueuedPort& port() noexcept { return q_; }

  /// Told the flight time of the steps; may be null (the default).
  void set_flight_time_listener(FlightTimeListener* l) noexcept { listener_ = l; }

  FcExit run_lockstep(const FcDriverSettings& s, app::FlightTask& fc, FcLockstepResult& res);
  /// A step that ends after the next deadline is an overrun: counted here and reported to the
  /// flight task's failsafe.
  FcExit run_realtime(const FcDriverSettings& s, app::FlightTask& fc, FcRealtimeResult& res);

 private:
  // The driver's own copy of the E2E receivers, fed the same frames as FlightTask's, tells
  // when a complete set has arrived without touching the flight task (a repeated or corrupt
  // frame completes nothing here either).
  struct SetWatcher {
    can::SensorReceiver sensors;
    can::TruthReceiver truth;
    std::uint64_t sensor_sets_used = 0;
    std::uint64_t truth_sets_used = 0;
    std::uint64_t sensor_complete_us = 0;  ///< receive time of the last closing frame
    std::uint64_t last_frame_us = 0;       ///< receive time of the last frame from the bus
    [[nodiscard]] bool sensor_ready() const { return sensors.counters().snapshots > sensor_sets_used; }
    [[nodiscard]] bool truth_ready() const { return truth.counters().snapshots > truth_sets_used; }
    void consume() {
      sensor_sets_used = sensors.counters().snapshots;
      truth_sets_used = truth.counters().snapshots;
    }
  };

  FcExit run_lockstep_real_sensors(const FcDriverSettings& s, app::FlightTask& fc, FcLockstepResult& res);
  void on_frame(const hal::ReceivedFrame& rf) noexcept;
  void pump() noexcept;
  template <typename Ready>
  bool pump_until(std::int64_t timeout_us, Ready ready, FcExit& why, bool one_set);

  QueuedPort q_;
  DriverEnv& env_;
  BusErrorReporter* errors_;
  SetWatcher w_;
  FlightTimeListener* listener_ = nullptr;
};

}  // namespace windhover::tools
