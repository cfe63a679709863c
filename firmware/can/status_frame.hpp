// The flight controller's failsafe status frame (0x120, FC -> bus): which degraded level the
// firmware is in, why, and how many transitions it has made. Sent at every transition and every
// 100 ms while the failsafe is engaged (never while nominal). E2E profile 1 like the sensor
// frames (CRC-8 in byte 0 over data ID 0x120, alive counter in byte 1), then byte-aligned
// little-endian fields, so the DBC describes every signal:
//   byte 2  level        0 nominal, 1 estimator fallback, 2 hold (controlled descent), 3 motors stop
//   byte 3  reason       safety::Reason of the last transition (0 none)
//   byte 4-5 transitions  transitions since start, saturating at 65535
//   byte 6-7 at_tick      control tick of the last transition, modulo 2^16 [10 ms]
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "firmware/can/e2e.hpp"
#include "hal/can_frame.hpp"

namespace windhover::can {

inline constexpr std::uint16_t kIdFcStatus = 0x120;

struct FcStatus {
  std::uint8_t level = 0;
  std::uint8_t reason = 0;
  std::uint16_t transitions = 0;
  std::uint16_t at_tick = 0;
};

/// One byte-aligned little-endian signal of the status frame (for the DBC and its test).
struct StatusSignal {
  std::string_view name;
  std::uint8_t start_bit;
  std::uint8_t length;
  std::string_view unit;
};
inline constexpr std::array<StatusSignal, 6> kFcStatusSignals{{
    {"crc", 0, 8, ""},
    {"counter", 8, 4, ""},
    {"level", 16, 8, ""},
    {"reason", 24, 8, ""},
    {"transitions", 32, 16, ""},
    {"at_tick", 48, 16, "10ms"},
}};

hal::CanFrame encode_fc_status(const FcStatus& status, AliveCounter counter) noexcept;

/// Checks ID, DLC, CRC and the counter byte's reserved bits; counter gets the alive counter.
/// Returns kOkFirst on success (no counter state is kept here), kUnknownId, kBadDlc, kBadCrc
/// or kMalformed otherwise.
RxStatus decode_fc_status(const hal::CanFrame& frame, FcStatus& out, std::uint8_t& counter) noexcept;

}  // namespace windhover::can
