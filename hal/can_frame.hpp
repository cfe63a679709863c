// A classic CAN frame as the firmware, the plant and every bus backend see it.
#pragma once

#include <array>
#include <cstdint>

namespace windhover::hal {

struct CanFrame {
  static constexpr std::uint32_t kMaxStdId = 0x7FFu;
  static constexpr std::uint32_t kMaxExtId = 0x1FFFFFFFu;

  std::uint32_t id = 0;     ///< 11-bit (extended = false) or 29-bit identifier, no flag bits
  bool extended = false;    ///< 29-bit identifier
  bool remote = false;      ///< remote transmission request (no data)
  bool error = false;       ///< error frame (id holds the CAN_ERR_* class bits)
  std::uint8_t len = 0;     ///< data length 0..8
  std::array<std::uint8_t, 8> data{};

  friend bool operator==(const CanFrame& a, const CanFrame& b) noexcept {
    if (a.id != b.id || a.extended != b.extended || a.remote != b.remote ||
        a.error != b.error || a.len != b.len) {
      return false;
    }
    for (std::uint8_t i = 0; i < a.len && i < 8; ++i) {
      if (a.data[i] != b.data[i]) return false;
    }
    return true;
  }
};

}  // namespace windhover::hal
