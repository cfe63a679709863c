#include "firmware/image/tick_stamp_port.hpp"

#include "firmware/can/dronecan.hpp"
#include "hal/slcan/tick_stamp.hpp"

namespace windhover::board {

namespace {

bool is_raw_command(const hal::CanFrame& f) noexcept {
  // The 29-bit message ID's data type field (bits 8..23; dronecan::message_id).
  return f.extended && !f.remote && ((f.id >> 8) & 0xFFFFu) == can::dronecan::kRawCommandTypeId;
}

}  // namespace

std::uint32_t TickStampPort::counts_since_tick() const noexcept {
  const SystickTime now = systick_now();
  return (now.ticks - tick_) * systick_period_counts() + now.counts;
}

void TickStampPort::begin_tick(std::uint32_t tick) noexcept {
  tick_ = tick;
  dispatch_counts_ = counts_since_tick();
  armed_ = true;
}

hal::SendStatus TickStampPort::send(const hal::CanFrame& frame) noexcept {
  const hal::SendStatus st = port_.send(frame);  // Uart::write returns after the last byte
  if (armed_ && st == hal::SendStatus::kOk && is_raw_command(frame)) {
    const std::uint32_t command_counts = counts_since_tick();
    armed_ = false;
    const hal::slcan::TickStampLine line =
        hal::slcan::encode_tick_stamp({tick_, command_counts, dispatch_counts_});
    uart_.write(line.data(), line.size());
  }
  return st;
}

}  // namespace windhover::board
