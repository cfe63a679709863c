// A simulated world for the two-process drivers: a SimClock that moves only when the driver
// waits or sleeps, and a scripted peer on the same in-memory bus that acts at the times it
// asks for. Reading the bus may cost simulated time (read_cost_us), so a driver that never
// waits still lets time, and its peer, move on.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>

#include "hal/mem/memory_bus.hpp"
#include "hal/mem/sim_clock.hpp"
#include "tools/lib/canproc/driver_env.hpp"

namespace windhover::tools::testing {

inline constexpr std::uint64_t kNever = std::numeric_limits<std::uint64_t>::max();

class Peer {
 public:
  virtual ~Peer() = default;
  /// Does what is due at now_us (or was, up to it); returns when it next wants to act (> now_us),
  /// kNever when only a frame from the driver could make it act again.
  virtual std::uint64_t poll(std::uint64_t now_us) = 0;
};

class SimEnv final : public DriverEnv {
 public:
  SimEnv(hal::SimClock& clock, const hal::MemoryBus::Port& own, Peer* peer) noexcept
      : clock_(clock), own_(own), peer_(peer) {}

  [[nodiscard]] const hal::Clock& clock() const noexcept override { return clock_; }
  bool sleep_until_us(std::uint64_t deadline_us) noexcept override {
    run_until(deadline_us);
    return true;
  }
  bool wait_readable(std::int64_t timeout_us) noexcept override {
    const std::uint64_t limit = timeout_us < 0 ? kNever : clock_.now_us() + static_cast<std::uint64_t>(timeout_us);
    for (;;) {
      const std::uint64_t next = poll();
      if (own_.pending() > 0) return true;
      if (next > limit) {
        if (limit == kNever) {
          ADD_FAILURE() << "the driver waits forever at t = " << clock_.now_us() << " us";
          return false;
        }
        clock_.set_us(limit);
        return true;
      }
      clock_.set_us(std::max(next, clock_.now_us()));
    }
  }
  [[nodiscard]] bool stop_requested() const noexcept override { return false; }

  /// Moves time on by dt_us, letting the peer act (a port read's cost).
  void spend(std::uint64_t dt_us) noexcept { run_until(clock_.now_us() + dt_us); }

 private:
  std::uint64_t poll() noexcept { return peer_ != nullptr ? peer_->poll(clock_.now_us()) : kNever; }
  void run_until(std::uint64_t t_us) noexcept {
    for (;;) {
      const std::uint64_t next = poll();
      if (next > t_us) break;
      clock_.set_us(std::max(next, clock_.now_us()));
    }
    clock_.set_us(std::max(t_us, clock_.now_us()));
  }

  hal::SimClock& clock_;
  const hal::MemoryBus::Port& own_;
  Peer* peer_;
};

/// The driver's port: every read costs simulated time (so a driver that does not wait still
/// lets its peer act), and, like a SocketCAN controller, it refuses to send while bus-off
/// (from a bus-off error frame it reads until the restart frame).
class DriverPort final : public hal::CanPort {
 public:
  DriverPort(hal::MemoryBus::Port& port, SimEnv& env, std::uint64_t read_cost_us) noexcept
      : port_(port), env_(env), cost_us_(read_cost_us) {}
  hal::SendStatus send(const hal::CanFrame& f) noexcept override {
    if (bus_off_) {
      ++refused_;
      return hal::SendStatus::kBusError;
    }
    return port_.send(f);
  }
  bool receive(hal::ReceivedFrame& out) noexcept override {
    if (cost_us_ != 0) env_.spend(cost_us_);
    if (!port_.receive(out)) return false;
    if (out.frame.error && (out.frame.id & 0x040u) != 0) bus_off_ = true;
    if (out.frame.error && (out.frame.id & 0x100u) != 0) bus_off_ = false;
    return true;
  }
  [[nodiscard]] std::uint64_t refused() const noexcept { return refused_; }

 private:
  hal::MemoryBus::Port& port_;
  SimEnv& env_;
  std::uint64_t cost_us_;
  bool bus_off_ = false;
  std::uint64_t refused_ = 0;
};

}  // namespace windhover::tools::testing
