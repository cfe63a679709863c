// DSDL (UAVCAN v0 / DroneCAN) serialization primitives for messages wider than one frame:
// scalars up to 64 bits, float16 and float32, written into and read from a caller's buffer.
//
// Bit order (libcanard's canardEncodeScalar): a field is cut
// into little-endian bytes, the last one holding the bits % 8 remaining bits, and each byte is
// written MSB first, fields back to back from bit 0 = MSB of byte 0.
// The one bit packer of the codec: the single-frame RawCommand and NodeStatus use it too.
//
// float16 (IEEE 754 binary16), DSDL's default saturated cast as pydronecan applies it: values
// beyond +-65504 and +-Inf encode as +-65504, NaN as 0x7FFF with the sign, everything else
// rounded to nearest with ties away from zero, subnormals included. That rounding is the one
// of libcanard's canardConvertNativeFloatToFloat16 and pydronecan's f16_from_f32 (not IEEE's
// ties-to-even: 4466.0f gives 0x6C5D, not 0x6C5C), so the bits on the wire are the ones those
// references send for every float in range. Decoding is exact: every binary16 is a float.
// float32: the value's own bits; NaN and Inf travel as they are (the float is already the
// caller's saturation point).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace windhover::can::dronecan {

/// Writes the low `bits` (1..64) bits of value at bit_offset; the caller checks the size.
void write_bits64(std::span<std::uint8_t> buf, std::size_t bit_offset, unsigned bits,
                  std::uint64_t value) noexcept;
/// Inverse of write_bits64 (no sign extension).
std::uint64_t read_bits64(std::span<const std::uint8_t> buf, std::size_t bit_offset,
                          unsigned bits) noexcept;
/// The same packer for fields of at most 32 bits, in 32-bit arithmetic (the single-frame
/// messages on the command's path: a 64-bit shift costs several instructions on the Cortex-M7).
void write_bits32(std::span<std::uint8_t> buf, std::size_t bit_offset, unsigned bits,
                  std::uint32_t value) noexcept;
std::uint32_t read_bits32(std::span<const std::uint8_t> buf, std::size_t bit_offset,
                          unsigned bits) noexcept;

/// Saturated conversion to binary16, ties away from zero (see the file comment).
std::uint16_t float_to_float16(float value) noexcept;
/// Exact conversion from binary16.
float float16_to_float(std::uint16_t half) noexcept;

/// Smallest and largest value of a signed field of `bits` bits (2..63).
constexpr std::int64_t signed_min(unsigned bits) noexcept {
  return -(std::int64_t{1} << (bits - 1u));
}
constexpr std::int64_t signed_max(unsigned bits) noexcept {
  return (std::int64_t{1} << (bits - 1u)) - 1;
}

/// Appends fields to a zeroed buffer. A field that does not fit sets overflow() and writes
/// nothing; every later field is then dropped too.
class BitWriter {
 public:
  explicit BitWriter(std::span<std::uint8_t> buf) noexcept;
  void put_unsigned(unsigned bits, std::uint64_t value) noexcept;
  /// Two's complement in `bits` bits; the caller has checked the range.
  void put_signed(unsigned bits, std::int64_t value) noexcept;
  void put_float16(float value) noexcept;
  void put_float32(float value) noexcept;
  void put_void(unsigned bits) noexcept;  ///< reserved bits, zero
  [[nodiscard]] std::size_t bit_count() const noexcept { return pos_; }
  [[nodiscard]] std::size_t byte_count() const noexcept { return (pos_ + 7u) / 8u; }
  [[nodiscard]] bool overflow() const noexcept { return overflow_; }

 private:
  bool reserve(unsigned bits) noexcept;
  std::span<std::uint8_t> buf_;
  std::size_t pos_ = 0;
  bool overflow_ = false;
};

/// Reads fields front to back. A read past the end sets overrun() and returns 0.
class BitReader {
 public:
  explicit BitReader(std::span<const std::uint8_t> buf) noexcept : buf_(buf) {}
  std::uint64_t get_unsigned(unsigned bits) noexcept;
  std::int64_t get_signed(unsigned bits) noexcept;  ///< sign-extended
  float get_float16() noexcept;
  float get_float32() noexcept;
  void skip(unsigned bits) noexcept;
  [[nodiscard]] std::size_t bit_position() const noexcept { return pos_; }
  [[nodiscard]] std::size_t remaining_bits() const noexcept {
    return buf_.size() * 8u > pos_ ? buf_.size() * 8u - pos_ : 0u;
  }
  /// The payload was consumed to its last byte: fewer than 8 bits (the padding) are left.
  [[nodiscard]] bool at_end() const noexcept { return remaining_bits() < 8u; }
  [[nodiscard]] bool overrun() const noexcept { return overrun_; }

 private:
  bool take(unsigned bits) noexcept;
  std::span<const std::uint8_t> buf_;
  std::size_t pos_ = 0;
  bool overrun_ = false;
};

}  // namespace windhover::can::dronecan
