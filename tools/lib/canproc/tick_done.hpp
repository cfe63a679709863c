// SIM_TICK_DONE, 0x1F8 (11-bit, DLC 0): a harness-only (SITL) frame that windhover-faultproxy
// sends to a lockstep plant each time the flight controller has answered a tick, whatever the
// injected faults then do to the answer (docs/faults.md, docs/can-protocol.md). It keeps the
// lockstep handshake of the two drivers apart from the faulted traffic, as the truth pair does
// towards the fc: a lockstep plant that has seen one waits for these rather than for RawCommands.
#pragma once

#include <cstdint>

#include "hal/can_frame.hpp"

namespace windhover::tools {

inline constexpr std::uint32_t kTickDoneId = 0x1F8;

inline hal::CanFrame tick_done_frame() noexcept {
  hal::CanFrame f;
  f.id = kTickDoneId;
  f.len = 0;
  return f;
}

inline bool is_tick_done(const hal::CanFrame& f) noexcept {
  return !f.extended && !f.remote && !f.error && f.id == kTickDoneId && f.len == 0;
}

}  // namespace windhover::tools
