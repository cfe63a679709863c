// The motion-capture frames (0x110..0x113, plant -> firmware): a lab's camera system has no
// standard DroneCAN message, so its samples travel as E2E-protected frames of the project's own,
// laid out like the sensor snapshot (signal_table.hpp, docs/can-protocol.md, docs/windhover.dbc).
//
// One sample = the 4 frames in ID order with one alive-counter value, 0x113 last; the counter
// has its own stream and advances once per sample (not per tick: a 50 Hz system advances it
// every other period). The sample carries its time of validity as the plant's tick number
// modulo 2^24 (valid_tick; the receiver widens it against its own time).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/can/e2e.hpp"
#include "firmware/can/sensor_frames.hpp"
#include "firmware/can/signal_table.hpp"
#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"

namespace windhover::can {

struct MocapFrameSample {
  std::array<double, 3> pos_m{};                       ///< world x, y, z [m]
  std::array<double, 4> quat_wxyz{1.0, 0.0, 0.0, 0.0};  ///< body -> world, unit
  std::uint32_t valid_tick = 0;                         ///< time of validity [ticks], mod 2^24
};

/// Fills out with 0x110..0x113 for one counter value; returns how many of the 7 scaled fields
/// were clipped (valid_tick is taken modulo 2^24).
std::size_t encode_mocap_frames(const MocapFrameSample& sample, AliveCounter counter,
                                std::array<hal::CanFrame, kMocapFrameCount>& out) noexcept;

/// E2E receiver of the mocap set (the same rules as SensorReceiver's snapshot).
class MocapReceiver : public FrameSetReceiver {
 public:
  explicit MocapReceiver(std::uint8_t max_delta = 2,
                         std::uint64_t max_set_span_us = kDefaultMaxSetSpan_us) noexcept;
  /// The latest complete sample, once; false when there is none new.
  bool take(MocapFrameSample& out) noexcept;
};

}  // namespace windhover::can
