// Seeded fault injection on a CAN link (docs/faults.md): a FaultyPort sits between a node and
// its port (in the lockstep runner: between the flight task and the in-memory bus; in the
// two-process set-up: inside windhover-fc / windhover-plant, or in windhover-faultproxy between
// two interfaces) and applies the FaultSpecs to the frames passing it.
//
// Directions: frames towards the flight controller (sensor and truth frames) and towards the
// plant (rotor commands, NodeStatus, status). drop, burst, delay, duplicate, reorder and bitflip
// act on every frame in both directions; freeze and sensor-bias on the sensor frames
// 0x100..0x107; esc-link on RawCommands; the sensor models' faults (gnss-outage, imu-bias-jump,
// gyro-stuck, baro-step, mag-interference) pass through: the plant injects them. Each spec draws from its own random stream (seed,
// spec index), so a flight with faults is repeatable.
#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "sitl/fault_spec.hpp"

namespace windhover::sitl {

enum class LinkDirection : std::uint8_t { kToFlightController, kToPlant };

struct FaultCounters {
  std::uint64_t frames = 0;       ///< frames offered to the injector
  std::uint64_t dropped = 0;      ///< by drop, burst or esc-link
  std::uint64_t delayed = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t reordered = 0;
  std::uint64_t bitflips = 0;
  std::uint64_t frozen = 0;       ///< sensor frames whose values were replaced by frozen ones
  std::uint64_t biased = 0;
};

class FaultInjector {
 public:
  FaultInjector(std::vector<FaultSpec> specs, std::uint64_t seed);

  /// Frame `f` passes at flight time t_us in direction dir; what comes out (now or later) is
  /// queued and handed out by release(). stamp_us: the frame's receive time on its port's
  /// clock (handed back, moved by any delay).
  void offer(const hal::CanFrame& f, LinkDirection dir, std::uint64_t t_us, std::uint64_t stamp_us = 0);
  /// The next frame of direction dir due by t_us, if any.
  bool release(LinkDirection dir, std::uint64_t t_us, hal::CanFrame& out);
  bool release(LinkDirection dir, std::uint64_t t_us, hal::ReceivedFrame& out);

  [[nodiscard]] const FaultCounters& counters() const noexcept { return cnt_; }
  [[nodiscard]] bool empty() const noexcept { return specs_.empty(); }
  /// Frames of direction dir offered but not yet released (delayed, or held for reordering).
  [[nodiscard]] std::size_t pending(LinkDirection dir) const noexcept;
  /// The earliest flight time [us] at which release(dir, ...) hands out a frame (a delayed
  /// frame falls due, a held one times out); UINT64_MAX when nothing is pending.
  [[nodiscard]] std::uint64_t next_due_us(LinkDirection dir) const noexcept;

 private:
  struct Pending {
    std::uint64_t due_us;
    std::uint64_t seq;
    hal::CanFrame frame;
    std::uint64_t stamp_us = 0;
  };
  struct Lane {
    std::deque<Pending> queue;  ///< sorted by (due_us, seq)
    bool holding = false;       ///< reorder: a frame waits behind the next one
    Pending held{};
  };
  void enqueue(Lane& lane, const hal::CanFrame& f, std::uint64_t due_us, std::uint64_t stamp_us);
  bool draw(std::size_t spec, double p);
  void freeze_frame(hal::CanFrame& f);
  void bias_frame(const FaultSpec& s, hal::CanFrame& f);

  std::vector<FaultSpec> specs_;
  std::vector<std::mt19937_64> rng_;
  Lane lanes_[2];
  std::uint64_t seq_ = 0;
  // freeze: the payload of each sensor frame when the freeze began (per ID 0x100..0x107).
  bool frozen_valid_[8] = {};
  hal::CanFrame frozen_[8]{};
  FaultCounters cnt_{};
};

/// A CanPort that passes the frames of `inner` through a FaultInjector. This port's side is
/// the node (e.g. the flight task): frames it sends travel in `outbound`, frames it receives
/// in the other direction. Flight time = clock.now_us() - origin_us.
class FaultyPort final : public hal::CanPort {
 public:
  /// outbound_faults = false: only received frames meet the faults (two processes given the
  /// same --fault flags then apply each fault once per direction).
  FaultyPort(hal::CanPort& inner, FaultInjector& injector, const hal::Clock& clock,
             LinkDirection outbound, bool outbound_faults = true, std::uint64_t origin_us = 0) noexcept
      : inner_(inner), inj_(injector), clock_(clock), out_(outbound),
        outbound_faults_(outbound_faults), origin_us_(origin_us) {}

  hal::SendStatus send(const hal::CanFrame& frame) noexcept override;
  bool receive(hal::ReceivedFrame& out) noexcept override;
  /// Sends the outbound frames whose delay has passed (the runner calls it before the other
  /// node reads the bus).
  void flush() noexcept;
  void set_origin_us(std::uint64_t origin_us) noexcept { origin_us_ = origin_us; }

 private:
  [[nodiscard]] std::uint64_t t_us() const noexcept;
  [[nodiscard]] LinkDirection inbound() const noexcept {
    return out_ == LinkDirection::kToPlant ? LinkDirection::kToFlightController : LinkDirection::kToPlant;
  }

  hal::CanPort& inner_;
  FaultInjector& inj_;
  const hal::Clock& clock_;
  LinkDirection out_;
  bool outbound_faults_;
  std::uint64_t origin_us_;
  hal::SendStatus last_send_ = hal::SendStatus::kOk;
};

}  // namespace windhover::sitl
