// What the two-process drivers (fc_driver, plant_driver) need from the world besides their CAN
// port: a monotonic clock, an absolute sleep, a wait for the next frame, and whether a stop was
// requested. windhover-fc and windhover-plant pass the real ones (SocketEnv:
// CLOCK_MONOTONIC, clock_nanosleep, poll, SIGINT/SIGTERM); the unit tests pass a simulated
// clock on which waiting is running the peer's scripted actions, so every path of a driver
// runs without processes or a CAN interface.
#pragma once

#include <cstdint>

#include "hal/clock.hpp"

namespace windhover::tools {

class DriverEnv {
 public:
  virtual ~DriverEnv() = default;
  /// The clock of deadlines and of the frames' receive stamps [us].
  [[nodiscard]] virtual const hal::Clock& clock() const noexcept = 0;
  /// Sleeps until deadline_us on clock(); false when a stop was requested first.
  virtual bool sleep_until_us(std::uint64_t deadline_us) noexcept = 0;
  /// Waits until a frame may be readable or timeout_us has passed (< 0: no limit; the wait
  /// may also end early, e.g. on a signal). false on a port error.
  virtual bool wait_readable(std::int64_t timeout_us) noexcept = 0;
  [[nodiscard]] virtual bool stop_requested() const noexcept = 0;

  [[nodiscard]] std::uint64_t now_us() const noexcept { return clock().now_us(); }
};

/// Told when a driver's flight runs, in flight time, so that what keys on flight time (the
/// windows of injected faults, --fault) follows the flight and not the process's start.
class FlightTimeListener {
 public:
  virtual ~FlightTimeListener() = default;
  /// Realtime: flight time 0 is origin_us on the driver's clock.
  virtual void armed(std::uint64_t origin_us) noexcept = 0;
  /// Lockstep: the control step of tick `tick` (flight time tick * Ts) is about to run.
  virtual void before_step(std::uint64_t tick) noexcept = 0;
};

}  // namespace windhover::tools
