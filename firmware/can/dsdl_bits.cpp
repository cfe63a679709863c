#include "firmware/can/dsdl_bits.hpp"

#include <bit>

namespace windhover::can::dronecan {
namespace {

constexpr std::uint32_t kF32SignMask = 0x80000000u;
constexpr std::uint32_t kF32Inf = 0x7F800000u;
constexpr std::uint32_t kF32Max16 = 0x477FE000u;        // 65504.0f, the largest binary16
constexpr std::uint32_t kF32MinNormal16 = 0x38800000u;  // 2^-14, the smallest normal binary16
constexpr std::uint16_t kF16Max = 0x7BFFu;
constexpr std::uint16_t kF16NaN = 0x7FFFu;

void put_bit(std::span<std::uint8_t> buf, std::size_t pos, bool bit) noexcept {
  const auto mask = static_cast<std::uint8_t>(0x80u >> (pos % 8u));
  std::uint8_t& b = buf[pos / 8u];
  b = bit ? static_cast<std::uint8_t>(b | mask) : static_cast<std::uint8_t>(b & ~mask);
}

bool get_bit(std::span<const std::uint8_t> buf, std::size_t pos) noexcept {
  return (buf[pos / 8u] & (0x80u >> (pos % 8u))) != 0;
}

/// Rounds m / 2^shift (shift >= 1) to nearest, ties away from zero.
std::uint32_t shift_round_half_away(std::uint32_t m, unsigned shift) noexcept {
  const std::uint32_t q = m >> shift;
  const std::uint32_t rem = m & ((1u << shift) - 1u);
  return rem >= (1u << (shift - 1u)) ? q + 1u : q;
}

}  // namespace

namespace {
// The one packer, in the width of the value: 32-bit fields (the single-frame RawCommand and
// NodeStatus, on the command's path) do not pay for 64-bit shifts on a 32-bit core.
template <class U>
void write_bits_as(std::span<std::uint8_t> buf, std::size_t bit_offset, unsigned bits, U value) noexcept {
  std::size_t pos = bit_offset;
  for (unsigned chunk_lsb = 0; chunk_lsb < bits; chunk_lsb += 8u) {
    const unsigned len = (bits - chunk_lsb) < 8u ? bits - chunk_lsb : 8u;
    const auto chunk = static_cast<unsigned>((value >> chunk_lsb) & ((1u << len) - 1u));
    for (unsigned i = len; i-- > 0;) put_bit(buf, pos++, ((chunk >> i) & 1u) != 0);
  }
}

template <class U>
U read_bits_as(std::span<const std::uint8_t> buf, std::size_t bit_offset, unsigned bits) noexcept {
  U value = 0;
  std::size_t pos = bit_offset;
  for (unsigned chunk_lsb = 0; chunk_lsb < bits; chunk_lsb += 8u) {
    const unsigned len = (bits - chunk_lsb) < 8u ? bits - chunk_lsb : 8u;
    U chunk = 0;
    for (unsigned i = 0; i < len; ++i) chunk = static_cast<U>((chunk << 1) | (get_bit(buf, pos++) ? 1u : 0u));
    value |= static_cast<U>(chunk << chunk_lsb);
  }
  return value;
}
}  // namespace

void write_bits64(std::span<std::uint8_t> buf, std::size_t bit_offset, unsigned bits,
                  std::uint64_t value) noexcept {
  write_bits_as(buf, bit_offset, bits, value);
}

std::uint64_t read_bits64(std::span<const std::uint8_t> buf, std::size_t bit_offset,
                          unsigned bits) noexcept {
  return read_bits_as<std::uint64_t>(buf, bit_offset, bits);
}

void write_bits32(std::span<std::uint8_t> buf, std::size_t bit_offset, unsigned bits,
                  std::uint32_t value) noexcept {
  write_bits_as(buf, bit_offset, bits, value);
}

std::uint32_t read_bits32(std::span<const std::uint8_t> buf, std::size_t bit_offset,
                          unsigned bits) noexcept {
  return read_bits_as<std::uint32_t>(buf, bit_offset, bits);
}

std::uint16_t float_to_float16(float value) noexcept {
  const std::uint32_t u = std::bit_cast<std::uint32_t>(value);
  const auto sign = static_cast<std::uint16_t>((u & kF32SignMask) >> 16);
  const std::uint32_t a = u & ~kF32SignMask;
  if (a > kF32Inf) return static_cast<std::uint16_t>(sign | kF16NaN);
  if (a > kF32Max16) return static_cast<std::uint16_t>(sign | kF16Max);  // saturated, Inf too
  const std::uint32_t exp32 = a >> 23;
  const std::uint32_t mant32 = a & 0x7FFFFFu;
  if (a < kF32MinNormal16) {
    // Subnormal binary16: the result is round(|value| * 2^24) = round(m * 2^(exp32 - 126)).
    // A float32 subnormal or anything below 2^-25 rounds to zero.
    if (exp32 < 102u) return sign;  // < 2^-25: below half the smallest subnormal
    const std::uint32_t m = mant32 | 0x800000u;
    return static_cast<std::uint16_t>(sign | shift_round_half_away(m, 126u - exp32));
  }
  // Normal: rebias the exponent (127 -> 15) and round the 23-bit mantissa to 10 bits; a carry
  // out of the mantissa moves into the exponent, which is the right result. Values above 65504
  // were saturated above, so the carry never reaches the Inf pattern.
  const std::uint32_t biased = ((exp32 - 112u) << 10) | (mant32 >> 13);
  const std::uint32_t rounded = (mant32 & 0x1FFFu) >= 0x1000u ? biased + 1u : biased;
  return static_cast<std::uint16_t>(sign | rounded);
}

float float16_to_float(std::uint16_t half) noexcept {
  const std::uint32_t sign = (static_cast<std::uint32_t>(half) & 0x8000u) << 16;
  const std::uint32_t exp16 = (half >> 10) & 0x1Fu;
  const std::uint32_t mant16 = half & 0x3FFu;
  std::uint32_t bits = 0;
  if (exp16 == 0) {
    if (mant16 == 0) {
      bits = sign;
    } else {
      // Subnormal m * 2^-24: normalise the mantissa into a float32 normal.
      std::uint32_t m = mant16;
      std::uint32_t e = 113u;  // float32 biased exponent of 2^-14
      while ((m & 0x400u) == 0) {
        m <<= 1;
        --e;
      }
      bits = sign | (e << 23) | ((m & 0x3FFu) << 13);
    }
  } else if (exp16 == 31u) {
    bits = sign | kF32Inf | (mant16 << 13);  // Inf, or NaN with its payload
  } else {
    bits = sign | ((exp16 + 112u) << 23) | (mant16 << 13);
  }
  return std::bit_cast<float>(bits);
}

BitWriter::BitWriter(std::span<std::uint8_t> buf) noexcept : buf_(buf) {
  for (std::uint8_t& b : buf_) b = 0;
}

bool BitWriter::reserve(unsigned bits) noexcept {
  if (overflow_ || pos_ + bits > buf_.size() * 8u) {
    overflow_ = true;
    return false;
  }
  return true;
}

void BitWriter::put_unsigned(unsigned bits, std::uint64_t value) noexcept {
  if (!reserve(bits)) return;
  write_bits64(buf_, pos_, bits, value);
  pos_ += bits;
}

void BitWriter::put_signed(unsigned bits, std::int64_t value) noexcept {
  // The conversion to uint64 is modular; write_bits64 keeps the low `bits` bits.
  put_unsigned(bits, static_cast<std::uint64_t>(value));
}

void BitWriter::put_float16(float value) noexcept { put_unsigned(16, float_to_float16(value)); }

void BitWriter::put_float32(float value) noexcept {
  put_unsigned(32, std::bit_cast<std::uint32_t>(value));
}

void BitWriter::put_void(unsigned bits) noexcept {
  if (!reserve(bits)) return;
  pos_ += bits;
}

bool BitReader::take(unsigned bits) noexcept {
  if (overrun_ || bits > remaining_bits()) {
    overrun_ = true;
    return false;
  }
  return true;
}

std::uint64_t BitReader::get_unsigned(unsigned bits) noexcept {
  if (!take(bits)) return 0;
  const std::uint64_t v = read_bits64(buf_, pos_, bits);
  pos_ += bits;
  return v;
}

std::int64_t BitReader::get_signed(unsigned bits) noexcept {
  const std::uint64_t raw = get_unsigned(bits);
  const std::uint64_t sign_bit = std::uint64_t{1} << (bits - 1u);
  // Sign extension without implementation-defined narrowing: (raw ^ s) - s.
  return static_cast<std::int64_t>(raw ^ sign_bit) - static_cast<std::int64_t>(sign_bit);
}

float BitReader::get_float16() noexcept {
  return float16_to_float(static_cast<std::uint16_t>(get_unsigned(16)));
}

float BitReader::get_float32() noexcept {
  return std::bit_cast<float>(static_cast<std::uint32_t>(get_unsigned(32)));
}

void BitReader::skip(unsigned bits) noexcept {
  if (take(bits)) pos_ += bits;
}

}  // namespace windhover::can::dronecan
