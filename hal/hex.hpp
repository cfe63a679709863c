// Hexadecimal digits of the text the project reads and writes: SLCAN lines (hal/slcan), the
// image's semihosting command line (firmware/image), candump logs (tools/lib/io). Header-only,
// no OS, constexpr: the firmware, the board and the host share the one definition.
#pragma once

#include <cstdint>
#include <string_view>

namespace windhover::hal {

/// The value of one hex digit (either case), or -1 for any other character.
constexpr int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/// s as a hex number; false (out unchanged) if s is empty, holds a non-hex character or has
/// more digits than UInt holds.
template <class UInt>
constexpr bool parse_hex(std::string_view s, UInt& out) noexcept {
  static_assert(UInt(-1) > UInt(0), "parse_hex is for unsigned types");
  if (s.empty() || s.size() > 2 * sizeof(UInt)) return false;
  UInt v = 0;
  for (char c : s) {
    const int d = hex_value(c);
    if (d < 0) return false;
    v = static_cast<UInt>((v << 4) | static_cast<UInt>(d));
  }
  out = v;
  return true;
}

}  // namespace windhover::hal
