// A hal::CanPort over another port (SocketCAN in the programs, the in-memory bus in the tests)
// that takes frames off it into a fixed queue first (pump), so a driver loop can look at what
// arrived (is the tick's snapshot complete? has the rotor command come?) before the flight task
// or the plant node drains it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can_port.hpp"
#include "hal/clock.hpp"

namespace windhover::tools {

class QueuedPort final : public hal::CanPort {
 public:
  static constexpr std::size_t kDepth = 256;  ///< frames; a tick carries about a dozen

  /// restamp: when set, receive() stamps frames with this clock instead of the kernel's
  /// receive time (lockstep: the plant's ESCs must see simulated time).
  explicit QueuedPort(hal::CanPort& port, const hal::Clock* restamp = nullptr) noexcept
      : port_(port), restamp_(restamp) {}

  hal::SendStatus send(const hal::CanFrame& frame) noexcept override { return port_.send(frame); }
  bool receive(hal::ReceivedFrame& out) noexcept override;

  /// Moves every frame the underlying port has now into the queue; calls on_frame(frame) for each.
  /// Returns the number moved. Frames beyond the queue depth are dropped and counted.
  template <typename F>
  std::size_t pump(F&& on_frame) noexcept {
    std::size_t n = 0;
    hal::ReceivedFrame rf;
    while (port_.receive(rf)) {
      on_frame(rf);
      push(rf);
      ++n;
    }
    return n;
  }

  /// As pump, but stops after the frame for which on_frame returns true; later frames stay in
  /// the socket. A lockstep reader takes one tick's frame set at a time this way, even when a
  /// fast sender (canplayer) has queued several.
  template <typename F>
  std::size_t pump_through(F&& on_frame) noexcept {
    std::size_t n = 0;
    hal::ReceivedFrame rf;
    while (port_.receive(rf)) {
      const bool stop = on_frame(rf);
      push(rf);
      ++n;
      if (stop) break;
    }
    return n;
  }

  [[nodiscard]] std::size_t pending() const noexcept { return count_; }
  [[nodiscard]] std::uint64_t overflows() const noexcept { return overflows_; }

 private:
  void push(const hal::ReceivedFrame& rf) noexcept;

  hal::CanPort& port_;
  const hal::Clock* restamp_;
  std::array<hal::ReceivedFrame, kDepth> queue_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::uint64_t overflows_ = 0;
};

}  // namespace windhover::tools
