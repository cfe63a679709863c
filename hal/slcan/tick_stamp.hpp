// The timer mode's tick stamp: a windhover line on the SLCAN link (not a Lawicel command), sent
// by the flight image right after the RawCommand of each SysTick tick (firmware/image/
// tick_stamp_port.hpp) and read by windhover-pil --realtime (tools/lib/pil/realtime_flight.hpp):
//
//   z TTTTTTTT CCCCCCCC DDDDDDDD \r      (no spaces: 'z', three 8-digit hex numbers, CR)
//
//   T  the SysTick interrupt the control step ran for (1: the first after "O")
//   C  core-clock counts (25 MHz, 40 ns each) from that interrupt to the moment the
//      RawCommand's last byte had been written to the UART
//   D  counts from that interrupt to the start of the step
//
// One definition for both ends, header-only and constexpr like hal/hex.hpp.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "hal/hex.hpp"

namespace windhover::hal::slcan {

struct TickStamp {
  std::uint32_t tick = 0;
  std::uint32_t command_counts = 0;   ///< interrupt -> the RawCommand's last UART byte [40 ns]
  std::uint32_t dispatch_counts = 0;  ///< interrupt -> start of the step [40 ns]
};

inline constexpr char kTickStampCommand = 'z';
inline constexpr std::uint32_t kTickStampCounts_Hz = 25'000'000;  ///< mps2's core clock
inline constexpr std::size_t kTickStampLine = 1 + 3 * 8 + 1;  ///< with the CR
using TickStampLine = std::array<char, kTickStampLine>;

constexpr TickStampLine encode_tick_stamp(const TickStamp& s) noexcept {
  constexpr char kDigits[] = "0123456789ABCDEF";
  TickStampLine line{};
  line[0] = kTickStampCommand;
  const std::uint32_t fields[3] = {s.tick, s.command_counts, s.dispatch_counts};
  for (std::size_t f = 0; f < 3; ++f) {
    for (std::size_t d = 0; d < 8; ++d) {
      line[1 + 8 * f + d] = kDigits[(fields[f] >> (28 - 4 * d)) & 0xFu];
    }
  }
  line[kTickStampLine - 1] = '\r';
  return line;
}

/// A stamp line without its CR; false (out unchanged) for any other line.
constexpr bool decode_tick_stamp(std::string_view line, TickStamp& out) noexcept {
  if (line.size() != kTickStampLine - 1 || line[0] != kTickStampCommand) return false;
  TickStamp s;
  // (no substr: it may throw; the length is checked above)
  auto field = [&line](std::size_t f) { return std::string_view(line.data() + 1 + 8 * f, 8); };
  if (!parse_hex(field(0), s.tick) || !parse_hex(field(1), s.command_counts) ||
      !parse_hex(field(2), s.dispatch_counts)) {
    return false;
  }
  out = s;
  return true;
}

}  // namespace windhover::hal::slcan
