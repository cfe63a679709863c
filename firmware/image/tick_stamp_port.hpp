// The flight image's CAN port in timer mode: the SLCAN port, and after each tick's RawCommand
// the tick stamp (hal/slcan/tick_stamp.hpp) on the same UART, so that the host can tell, per
// tick, how long after its SysTick interrupt the command's last byte left, and in which tick.
//
// Not armed until begin_tick() (lockstep never calls it): a lockstep run's bytes are unchanged.
// The stamp is written after the command, so it costs the command nothing; it is read from the
// SysTick counter (board::systick_now), 40 ns per count of the 25 MHz core clock.
#pragma once

#include <cstdint>

#include "hal/board/mps2/board.hpp"
#include "hal/can_port.hpp"
#include "hal/slcan/slcan_port.hpp"

namespace windhover::board {

class TickStampPort final : public hal::CanPort {
 public:
  TickStampPort(hal::SlcanPort& port, Uart& uart) noexcept : port_(port), uart_(uart) {}

  /// A control step for SysTick interrupt `tick` starts now: its RawCommand will be stamped.
  void begin_tick(std::uint32_t tick) noexcept;

  hal::SendStatus send(const hal::CanFrame& frame) noexcept override;
  bool receive(hal::ReceivedFrame& out) noexcept override { return port_.receive(out); }

 private:
  [[nodiscard]] std::uint32_t counts_since_tick() const noexcept;

  hal::SlcanPort& port_;
  Uart& uart_;
  std::uint32_t tick_ = 0;
  std::uint32_t dispatch_counts_ = 0;
  bool armed_ = false;  ///< a step has begun and its RawCommand is not stamped yet
};

}  // namespace windhover::board
