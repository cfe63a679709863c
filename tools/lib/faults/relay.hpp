// windhover-faultproxy's relay (tools/faultproxy/main.cpp): frames between the flight
// controller's CAN port and the plant's, through one sitl::FaultInjector (docs/faults.md).
// Frames read on the plant's side travel towards the flight controller
// (LinkDirection::kToFlightController), frames read on the fc's side towards the plant.
//
// Flight time, the clock of the faults' windows and delays:
// - realtime: the relay's clock since the first frame read on the plant's side (the plant's
//   first sensor frame; start the fc and the proxy before the plant).
// - lockstep: k Ts, k the plant's tick: the sample tick that closes each sensor snapshot
//   (0x107); the frames of a snapshot before its 0x107 count as the tick after the last one
//   seen. A delayed frame is released with the first frame of a later tick whose time has
//   reached its due time: in lockstep a delay is rounded up to whole ticks.
//   The lockstep handshake stays out of the faults' reach: the truth pair (0x1F0, 0x1F1,
//   harness-only) passes unfaulted and ends the fc's tick even when the snapshot did not come
//   through, and for every RawCommand the fc sends the plant gets a SIM_TICK_DONE
//   (tools/lib/canproc/tick_done.hpp) whatever became of the command.
//
// The relay works on any hal::CanPort and hal::Clock, so tests run it over in-memory buses
// with a simulated clock; run_relay's waiting and stopping come in through RelayEnv.
#pragma once

#include <cstdint>
#include <limits>

#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "sitl/fault_injector.hpp"

namespace windhover::tools {

enum class RelayMode : std::uint8_t { kLockstep, kRealtime };

struct RelayDirectionStats {
  std::uint64_t received = 0;       ///< data and remote frames read on the source side
  std::uint64_t relayed = 0;        ///< frames sent on the other side (duplicates included)
  std::uint64_t send_failures = 0;  ///< frames the destination port refused
  std::uint64_t error_frames = 0;   ///< error frames read on the source side (never relayed)
  std::uint64_t unfaulted = 0;      ///< lockstep, towards the fc: truth frames passed around the faults
  std::uint64_t tick_done = 0;      ///< lockstep, towards the plant: SIM_TICK_DONE frames sent
  sitl::FaultCounters faults{};     ///< what the injector did to this direction
};

class FaultRelay {
 public:
  static constexpr std::uint64_t kNever = std::numeric_limits<std::uint64_t>::max();

  /// clock: the time of the relay (realtime flight time and the quiet timeout).
  FaultRelay(hal::CanPort& fc_side, hal::CanPort& plant_side, sitl::FaultInjector& injector,
             RelayMode mode, const hal::Clock& clock) noexcept
      : fc_(fc_side), plant_(plant_side), inj_(injector), mode_(mode), clock_(clock) {}
  FaultRelay(const FaultRelay&) = delete;
  FaultRelay& operator=(const FaultRelay&) = delete;

  /// Takes every frame waiting on both ports through the injector and sends what is due on
  /// the other side; returns the number of frames taken.
  std::size_t pump() noexcept;

  /// Clock time [us] at which a delayed or held frame falls due; kNever when none does on the
  /// clock (nothing pending, or lockstep, where only a later tick's frames move flight time).
  [[nodiscard]] std::uint64_t next_due_us() const noexcept;
  /// Flight time now [us] (0 before the plant's first frame).
  [[nodiscard]] std::uint64_t flight_time_us() const noexcept;
  /// Whether a frame has been read on either side, and the clock time of the last one.
  [[nodiscard]] bool any_frame() const noexcept { return any_frame_; }
  [[nodiscard]] std::uint64_t last_frame_us() const noexcept { return last_frame_us_; }
  [[nodiscard]] const RelayDirectionStats& stats(sitl::LinkDirection dir) const noexcept {
    return stats_[static_cast<int>(dir)];
  }
  /// Frames of dir still held by the injector (delayed or held for reordering).
  [[nodiscard]] std::size_t pending(sitl::LinkDirection dir) const noexcept { return inj_.pending(dir); }

 private:
  void take(const hal::ReceivedFrame& rf, sitl::LinkDirection dir) noexcept;
  void release(sitl::LinkDirection dir) noexcept;
  static void send(hal::CanPort& to, const hal::CanFrame& f, RelayDirectionStats& st) noexcept;
  void follow_plant_tick(const hal::CanFrame& f) noexcept;

  hal::CanPort& fc_;
  hal::CanPort& plant_;
  sitl::FaultInjector& inj_;
  RelayMode mode_;
  const hal::Clock& clock_;
  RelayDirectionStats stats_[2]{};
  bool any_frame_ = false;
  std::uint64_t last_frame_us_ = 0;
  bool started_ = false;        ///< the plant's first frame has been read
  std::uint64_t origin_us_ = 0;  ///< realtime: clock time of flight time 0
  bool tick_seen_ = false;       ///< lockstep: a closing frame 0x107 has been read
  std::uint64_t last_tick_ = 0;  ///< lockstep: its sample tick
  std::uint64_t tick_ = 0;       ///< lockstep: the plant's tick now
};

enum class RelayExit : std::uint8_t { kIdle, kSignal, kNoTraffic, kPortError };
const char* to_string(RelayExit e) noexcept;

/// What run_relay needs from the world besides the ports: the relay's clock, a wait for a
/// frame on either port, and whether a stop (SIGINT, SIGTERM) was asked for.
class RelayEnv {
 public:
  virtual ~RelayEnv() = default;
  [[nodiscard]] virtual std::uint64_t now_us() const noexcept = 0;
  /// Waits until a frame may be readable on either port or timeout_us passed (< 0: no limit;
  /// it may end early). false on a port error.
  virtual bool wait_readable(std::int64_t timeout_us) noexcept = 0;
  [[nodiscard]] virtual bool stop_requested() const noexcept = 0;
};

struct RelaySettings {
  double start_timeout_s = 0.0;  ///< no frame at all within this: kNoTraffic; 0 waits forever
  double idle_exit_s = 1.0;      ///< after the first frame, both sides silent this long: kIdle; 0 never
};

/// Relays until the bus is quiet (idle_exit_s on the env's clock), a stop is asked for, a port
/// fails, or nothing came within start_timeout_s.
RelayExit run_relay(FaultRelay& relay, RelayEnv& env, const RelaySettings& s);

}  // namespace windhover::tools
