// DSDL primitives (firmware/can/dsdl_bits.hpp): fields pack to the reference vectors and
// round-trip at every width and offset; float16 against libcanard's test
// vectors (tests/test_float16.cpp) and against an oracle built here from the 65536 binary16
// values (nearest, ties away from zero, saturated); the writer's and reader's bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "firmware/can/dronecan.hpp"
#include "firmware/can/dsdl_bits.hpp"

namespace dc = windhover::can::dronecan;

TEST(DsdlBits, Write64PacksTheReferenceVectors) {
  // The one bit packer of the codec (RawCommand and NodeStatus use it too): the ESC RawCommand
  // vector of tests/firmware/can/test_dronecan.cpp (int14 0, 4096, 8191, -8192 back to back)
  // and NodeStatus's 32+2+3+3+16 bits, each field written by write_bits64 on its own.
  std::array<std::uint8_t, 7> cmd{};
  cmd.fill(0xA5);  // write_bits64 sets and clears bits: no stale bit may survive
  std::size_t bit = 0;
  for (const std::int32_t c : {0, 4096, 8191, -8192}) {
    dc::write_bits64(cmd, bit, 14, static_cast<std::uint32_t>(c) & 0x3FFFu);
    bit += 14;
  }
  for (std::size_t i = bit; i < cmd.size() * 8; ++i) dc::write_bits64(cmd, i, 1, 0);
  EXPECT_EQ(cmd, (std::array<std::uint8_t, 7>{0x00, 0x00, 0x01, 0x0F, 0xF7, 0xC0, 0x20}));
  EXPECT_EQ(dc::read_bits64(cmd, 28, 14), 8191u);
  EXPECT_EQ(dc::read_bits64(cmd, 42, 14), 0x2000u);

  std::array<std::uint8_t, 7> ns{};
  dc::write_bits64(ns, 0, 32, 0xDEADBEEF);
  dc::write_bits64(ns, 32, 2, 3);
  dc::write_bits64(ns, 34, 3, 2);
  dc::write_bits64(ns, 37, 3, 5);
  dc::write_bits64(ns, 40, 16, 0xA55A);
  EXPECT_EQ(ns, (std::array<std::uint8_t, 7>{0xEF, 0xBE, 0xAD, 0xDE, 0b11'010'101, 0x5A, 0xA5}));
}

TEST(DsdlBits, Write32AgreesWithWrite64UpTo32Bits) {
  // The packer's 32-bit width (RawCommand, NodeStatus) against its 64-bit one.
  std::mt19937_64 rng(64);
  for (unsigned bits = 1; bits <= 32; ++bits) {
    for (std::size_t offset = 0; offset < 16; ++offset) {
      const std::uint64_t v = rng();
      std::array<std::uint8_t, 8> a{};
      std::array<std::uint8_t, 8> b{};
      a.fill(0x5A);
      b.fill(0x5A);
      dc::write_bits32(a, offset, bits, static_cast<std::uint32_t>(v));
      dc::write_bits64(b, offset, bits, v);
      ASSERT_EQ(a, b) << bits << "@" << offset;
      ASSERT_EQ(dc::read_bits64(b, offset, bits), dc::read_bits32(a, offset, bits));
    }
  }
}

TEST(DsdlBits, Write64RoundTripsEveryWidthAndOffsetWithoutTouchingNeighbours) {
  std::mt19937_64 rng(65);
  for (unsigned bits = 1; bits <= 64; ++bits) {
    for (std::size_t offset = 0; offset < 24; ++offset) {
      const std::uint64_t mask = bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
      const std::uint64_t v = rng() & mask;
      std::array<std::uint8_t, 12> buf{};
      buf.fill(0xFF);
      dc::write_bits64(buf, offset, bits, v);
      ASSERT_EQ(dc::read_bits64(buf, offset, bits), v);
      for (std::size_t i = 0; i < offset; ++i) ASSERT_EQ(dc::read_bits64(buf, i, 1), 1u);
      for (std::size_t i = offset + bits; i < 96; ++i) ASSERT_EQ(dc::read_bits64(buf, i, 1), 1u);
    }
  }
}

TEST(DsdlBits, LittleEndianBytesMsbFirst) {
  // int37 -1 at offset 0: four 0xFF bytes, then the 5 remaining bits as the top of byte 4.
  std::array<std::uint8_t, 6> buf{};
  dc::BitWriter w(buf);
  w.put_signed(37, -1);
  w.put_unsigned(3, 0b101);
  EXPECT_EQ(buf, (std::array<std::uint8_t, 6>{0xFF, 0xFF, 0xFF, 0xFF, 0b11111'101, 0}));
  dc::BitReader r(buf);
  EXPECT_EQ(r.get_signed(37), -1);
  EXPECT_EQ(r.get_unsigned(3), 0b101u);
}

TEST(DsdlBits, SignedFieldsAtTheirLimits) {
  for (const unsigned bits : {27u, 36u, 37u}) {
    for (const std::int64_t v : {dc::signed_min(bits), std::int64_t{-1}, std::int64_t{0},
                                 std::int64_t{1}, dc::signed_max(bits)}) {
      std::array<std::uint8_t, 8> buf{};
      dc::BitWriter w(buf);
      w.put_unsigned(3, 7);
      w.put_signed(bits, v);
      dc::BitReader r(buf);
      EXPECT_EQ(r.get_unsigned(3), 7u);
      EXPECT_EQ(r.get_signed(bits), v) << bits;
    }
  }
}

TEST(DsdlBits, WriterAndReaderBounds) {
  std::array<std::uint8_t, 2> buf{0xAA, 0xAA};
  dc::BitWriter w(buf);
  EXPECT_EQ(buf, (std::array<std::uint8_t, 2>{0, 0}));  // the writer zeroes its buffer
  w.put_unsigned(12, 0xFFF);
  EXPECT_FALSE(w.overflow());
  w.put_unsigned(5, 0x1F);  // one bit too many: nothing written
  EXPECT_TRUE(w.overflow());
  w.put_unsigned(1, 1);  // and nothing after it either
  EXPECT_EQ(buf, (std::array<std::uint8_t, 2>{0xFF, 0xF0}));
  EXPECT_EQ(w.bit_count(), 12u);
  dc::BitReader r(buf);
  EXPECT_EQ(r.get_unsigned(12), 0xFFFu);
  EXPECT_EQ(r.remaining_bits(), 4u);
  EXPECT_TRUE(r.at_end());
  EXPECT_EQ(r.get_unsigned(5), 0u);
  EXPECT_TRUE(r.overrun());
}

TEST(DsdlFloat16, LibcanardVectors) {
  // libcanard tests/test_float16.cpp ("generated manually with libuavcan and numpy.float16()").
  EXPECT_EQ(dc::float_to_float16(0.0f), 0b0000000000000000);
  EXPECT_EQ(dc::float_to_float16(1.0f), 0b0011110000000000);
  EXPECT_EQ(dc::float_to_float16(-2.0f), 0b1100000000000000);
  EXPECT_EQ(dc::float_to_float16(-65519.0f), 0b1111101111111111);  // -max
  EXPECT_EQ(dc::float_to_float16(std::nanf("")), 0b0111111111111111);
  // libcanard gives +Inf (0x7C00) for 999999; DSDL's saturated cast, as pydronecan applies it
  // before converting, gives the largest finite value.
  EXPECT_EQ(dc::float_to_float16(999999.0f), 0x7BFF);
  EXPECT_EQ(dc::float_to_float16(INFINITY), 0x7BFF);
  EXPECT_EQ(dc::float_to_float16(-INFINITY), 0xFBFF);

  EXPECT_EQ(dc::float16_to_float(0b0000000000000000), 0.0f);
  EXPECT_EQ(dc::float16_to_float(0b0011110000000000), 1.0f);
  EXPECT_EQ(dc::float16_to_float(0b1100000000000000), -2.0f);
  EXPECT_EQ(dc::float16_to_float(0b1111101111111111), -65504.0f);
  EXPECT_TRUE(std::isinf(dc::float16_to_float(0b0111110000000000)));
  EXPECT_TRUE(std::isnan(dc::float16_to_float(0b0111111111111111)));
  // BackAndForth: -1000 .. 1000 in steps of 0.5 survive.
  for (float x = -1000.0f; x <= 1000.0f; x += 0.5f) {
    ASSERT_EQ(dc::float16_to_float(dc::float_to_float16(x)), x);
  }
}

TEST(DsdlFloat16, EveryBinary16DecodesAndEncodesBack) {
  for (std::uint32_t h = 0; h < 65536; ++h) {
    const auto half = static_cast<std::uint16_t>(h);
    const float f = dc::float16_to_float(half);
    const bool nan = (h & 0x7C00u) == 0x7C00u && (h & 0x3FFu) != 0;
    const bool inf = (h & 0x7FFFu) == 0x7C00u;
    if (nan) {
      ASSERT_TRUE(std::isnan(f));
      ASSERT_EQ(dc::float_to_float16(f), (h & 0x8000u) | 0x7FFFu);
    } else if (inf) {
      ASSERT_TRUE(std::isinf(f));
    } else {
      ASSERT_EQ(dc::float_to_float16(f), half) << std::hex << h;
      ASSERT_EQ(std::signbit(f), (h & 0x8000u) != 0);
    }
  }
  // The decoded value is the definition's: (-1)^s * 2^(e-15) * (1 + m/1024), or 2^-14 * m/1024.
  EXPECT_EQ(dc::float16_to_float(0x0001), std::ldexp(1.0f, -24));
  EXPECT_EQ(dc::float16_to_float(0x03FF), std::ldexp(1023.0f, -24));
  EXPECT_EQ(dc::float16_to_float(0x0400), std::ldexp(1.0f, -14));
  EXPECT_EQ(dc::float16_to_float(0x7BFF), 65504.0f);
}

namespace {

/// The oracle: the nearest binary16 by exhaustive search over the sorted finite values, ties
/// away from zero, values beyond 65504 saturated.
class NearestHalf {
 public:
  NearestHalf() {
    for (std::uint32_t h = 0; h <= 0x7BFFu; ++h) pos_.push_back(ldexp_value(h));
  }
  std::uint16_t operator()(float f) const {
    const double a = std::fabs(static_cast<double>(f));
    const std::uint16_t sign = std::signbit(f) ? 0x8000u : 0u;
    if (a >= pos_.back()) return static_cast<std::uint16_t>(sign | 0x7BFFu);
    const auto it = std::upper_bound(pos_.begin(), pos_.end(), a);  // first above a
    const auto hi = static_cast<std::uint16_t>(it - pos_.begin());
    const auto lo = static_cast<std::uint16_t>(hi - 1u);
    const double dlo = a - pos_[lo];
    const double dhi = pos_[hi] - a;
    return static_cast<std::uint16_t>(sign | (dhi <= dlo ? hi : lo));
  }
  [[nodiscard]] double value(std::uint16_t h) const { return pos_[h]; }

 private:
  static double ldexp_value(std::uint32_t h) {
    const std::uint32_t e = h >> 10;
    const std::uint32_t m = h & 0x3FFu;
    return e == 0 ? std::ldexp(static_cast<double>(m), -24)
                  : std::ldexp(1.0 + static_cast<double>(m) / 1024.0, static_cast<int>(e) - 15);
  }
  std::vector<double> pos_;
};

}  // namespace

TEST(DsdlFloat16, NearestWithTiesAwayFromZeroAgainstAnExhaustiveOracle) {
  const NearestHalf oracle;
  // Every midpoint between neighbours (the ties), and just beside each.
  for (std::uint16_t h = 0; h < 0x7BFFu; ++h) {
    const double mid = 0.5 * (oracle.value(h) + oracle.value(static_cast<std::uint16_t>(h + 1)));
    const auto m = static_cast<float>(mid);  // exact: a midpoint has 12 significant bits
    ASSERT_EQ(static_cast<double>(m), mid);
    for (const float f : {m, std::nextafter(m, 0.0f), std::nextafter(m, INFINITY), -m}) {
      ASSERT_EQ(dc::float_to_float16(f), oracle(f)) << f;
    }
  }
  // A million random float32 patterns (NaN aside).
  std::mt19937 rng(16);
  for (int i = 0; i < 1'000'000; ++i) {
    const float f = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
    if (std::isnan(f)) continue;
    ASSERT_EQ(dc::float_to_float16(f), oracle(f)) << f;
  }
  // A known tie: 4466 lies halfway between 4464 (0x6C5C) and 4468 (0x6C5D).
  EXPECT_EQ(dc::float_to_float16(4466.0f), 0x6C5D);
  EXPECT_EQ(dc::float_to_float16(-4466.0f), 0xEC5D);
}
