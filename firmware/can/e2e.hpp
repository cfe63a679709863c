// End-to-end protection of the project's sensor frames, after AUTOSAR E2E profile 1 (the usual
// CAN layout): CRC-8 SAE J1850 in byte 0, a 4-bit alive counter 0..14 in the low nibble of
// byte 1, and a 16-bit data ID (= the CAN ID) that the CRC covers but the bus never carries.
//
// Profile 1 here uses start value 0x00 and final XOR 0x00. The CRC core takes both as
// parameters so it can also be checked against the published CRC-8/SAE-J1850 check value
// ("123456789", init 0xFF, xorout 0xFF -> 0x4B).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace windhover::can {

inline constexpr std::uint8_t kCrc8J1850Poly = 0x1D;

/// One byte through CRC-8 SAE J1850 (poly 0x1D, MSB first, not reflected).
constexpr std::uint8_t crc8_j1850_update(std::uint8_t crc, std::uint8_t byte) noexcept {
  crc = static_cast<std::uint8_t>(crc ^ byte);
  for (int bit = 0; bit < 8; ++bit) {
    const bool msb = (crc & 0x80u) != 0;
    crc = static_cast<std::uint8_t>(crc << 1);
    if (msb) crc = static_cast<std::uint8_t>(crc ^ kCrc8J1850Poly);
  }
  return crc;
}

/// CRC-8 SAE J1850 over data with the given start value and final XOR.
constexpr std::uint8_t crc8_j1850(std::span<const std::uint8_t> data, std::uint8_t init,
                                  std::uint8_t xor_out) noexcept {
  std::uint8_t crc = init;
  for (const std::uint8_t b : data) crc = crc8_j1850_update(crc, b);
  return static_cast<std::uint8_t>(crc ^ xor_out);
}

/// Classic-CAN payload size of every E2E-protected project frame [bytes].
inline constexpr std::size_t kE2eFrameLen = 8;

/// The profile-1 CRC of a frame: over data_id low byte, data_id high byte, then bytes 1..7 of
/// data (byte 0 is where the CRC goes and is not covered). Start value 0x00, final XOR 0x00.
constexpr std::uint8_t e2e_crc(std::uint16_t data_id,
                               const std::array<std::uint8_t, 8>& data) noexcept {
  std::uint8_t crc = 0x00;
  crc = crc8_j1850_update(crc, static_cast<std::uint8_t>(data_id & 0xFFu));
  crc = crc8_j1850_update(crc, static_cast<std::uint8_t>(data_id >> 8));
  for (std::size_t i = 1; i < kE2eFrameLen; ++i) crc = crc8_j1850_update(crc, data[i]);
  return crc;
}

/// Alive counter of profile 1: 0..14, wraps 14 -> 0; 15 is never sent.
class AliveCounter {
 public:
  static constexpr std::uint8_t kModulus = 15;

  constexpr AliveCounter() noexcept = default;
  /// Any value is reduced modulo 15, so an AliveCounter never holds 15.
  constexpr explicit AliveCounter(std::uint8_t v) noexcept
      : value_(static_cast<std::uint8_t>(v % kModulus)) {}

  [[nodiscard]] constexpr std::uint8_t value() const noexcept { return value_; }
  [[nodiscard]] constexpr AliveCounter next() const noexcept {
    return AliveCounter(static_cast<std::uint8_t>(value_ + 1u));
  }
  /// Advances by one (14 -> 0) and returns the new value.
  constexpr AliveCounter& advance() noexcept {
    *this = next();
    return *this;
  }
  friend constexpr bool operator==(AliveCounter a, AliveCounter b) noexcept = default;

 private:
  std::uint8_t value_ = 0;
};

/// (received - last) modulo 15, both in 0..14.
constexpr std::uint8_t alive_delta(std::uint8_t received, std::uint8_t last) noexcept {
  return static_cast<std::uint8_t>((received + AliveCounter::kModulus - last) %
                                   AliveCounter::kModulus);
}

/// Result of checking one received frame.
enum class RxStatus : std::uint8_t {
  kOk,             ///< delta 1: accepted
  kOkFirst,        ///< first frame seen for this ID: accepted, initialises the counter
  kOkSomeLost,     ///< 1 < delta <= max_delta: accepted, delta - 1 frames counted as lost
  kRepeated,       ///< delta 0: rejected (stale or duplicated frame)
  kWrongSequence,  ///< delta > max_delta: rejected; the counter resynchronises to this frame
  kBadCrc,         ///< CRC mismatch: rejected, counter state untouched
  kBadDlc,         ///< not 8 data bytes: rejected
  kMalformed,      ///< CRC fine but counter 15 or reserved bits 6..7 of byte 1 set: rejected
  kUnknownId,      ///< not a frame of this stream (other ID, extended, remote or error frame)
};

/// True for the states in which the frame's data may be used.
constexpr bool accepted(RxStatus s) noexcept {
  return s == RxStatus::kOk || s == RxStatus::kOkFirst || s == RxStatus::kOkSomeLost;
}

/// Profile-1 counter state machine for one data ID (everything after the CRC check).
class E2eCounterCheck {
 public:
  /// Outcome of one counter check; lost = frames skipped (only for kOkSomeLost).
  struct Result {
    RxStatus status;
    std::uint8_t lost;
  };

  constexpr E2eCounterCheck() noexcept = default;
  /// max_delta in 1..14 (clamped): the largest counter step still accepted.
  constexpr explicit E2eCounterCheck(std::uint8_t max_delta) noexcept
      : max_delta_(max_delta < 1 ? std::uint8_t{1}
                                 : (max_delta > 14 ? std::uint8_t{14} : max_delta)) {}

  /// counter must be 0..14 (the caller rejects 15 as malformed before this).
  constexpr Result check(std::uint8_t counter) noexcept {
    if (!initialised_) {
      initialised_ = true;
      last_ = counter;
      return {RxStatus::kOkFirst, 0};
    }
    const std::uint8_t delta = alive_delta(counter, last_);
    if (delta == 0) return {RxStatus::kRepeated, 0};
    last_ = counter;  // also on wrong sequence: the next frame is judged against this one
    if (delta == 1) return {RxStatus::kOk, 0};
    if (delta <= max_delta_) return {RxStatus::kOkSomeLost, static_cast<std::uint8_t>(delta - 1)};
    return {RxStatus::kWrongSequence, 0};
  }

  constexpr void reset() noexcept { initialised_ = false; last_ = 0; }
  [[nodiscard]] constexpr std::uint8_t max_delta() const noexcept { return max_delta_; }
  [[nodiscard]] constexpr bool initialised() const noexcept { return initialised_; }
  [[nodiscard]] constexpr std::uint8_t last() const noexcept { return last_; }

 private:
  std::uint8_t max_delta_ = 2;
  bool initialised_ = false;
  std::uint8_t last_ = 0;
};

}  // namespace windhover::can
