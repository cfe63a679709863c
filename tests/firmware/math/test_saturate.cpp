// Tests of firmware/math/saturate.hpp against a long-double reference (x86 long double has a
// 64-bit significand, so every bound up to int64 is exact in it): exhaustive over every 16-bit
// integer and its rounding boundaries, every float whose top 16 bits vary, randomized doubles
// (seeded, replayable), and the named edge cases for every width the CAN codec uses.
#include "firmware/math/saturate.hpp"  // first: the header must be self-contained

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "tests/firmware/math/seed.hpp"

namespace windhover::math {
namespace {

static_assert(std::numeric_limits<long double>::digits >= 64, "the reference needs x87 long double");

template <class F>
Guarded<std::int64_t> reference(F x, std::int64_t lo, std::int64_t hi) {
  if (std::isnan(x)) return {0 < lo ? lo : (0 > hi ? hi : 0), true};
  const long double r = std::round(static_cast<long double>(x));  // ties away from zero
  if (r < static_cast<long double>(lo)) return {lo, true};
  if (r > static_cast<long double>(hi)) return {hi, true};
  return {static_cast<std::int64_t>(r), false};
}

/// One integer width under test, with the public function that converts to it.
struct Width {
  const char* name;
  std::int64_t lo;
  std::int64_t hi;
  Guarded<std::int64_t> (*from_double)(double);
  Guarded<std::int64_t> (*from_float)(float);
};

template <class I, class F>
Guarded<std::int64_t> via_cast(F x) {
  const Guarded<I> g = saturate_cast<I>(x);
  return {static_cast<std::int64_t>(g.value), g.intervened};
}
template <unsigned Bits, class F>
Guarded<std::int64_t> via_signed_bits(F x) {
  const auto g = saturate_signed_bits<Bits>(x);
  return {g.value, g.intervened};
}
template <unsigned Bits, class F>
Guarded<std::int64_t> via_unsigned_bits(F x) {
  const auto g = saturate_unsigned_bits<Bits>(x);
  return {static_cast<std::int64_t>(g.value), g.intervened};
}

template <class I>
constexpr Width cast_width(const char* name) {
  return {name, std::numeric_limits<I>::min(), std::numeric_limits<I>::max(), &via_cast<I, double>,
          &via_cast<I, float>};
}

// Every width the codec uses (int14 ESC command, int24/uint24 sensor fields, uint8/16/32), plus
// the other standard ones.
const Width kWidths[] = {
    cast_width<std::int8_t>("int8"),
    cast_width<std::uint8_t>("uint8"),
    {"int14", -8192, 8191, &via_signed_bits<14, double>, &via_signed_bits<14, float>},
    cast_width<std::int16_t>("int16"),
    cast_width<std::uint16_t>("uint16"),
    {"int24", -8388608, 8388607, &via_signed_bits<24, double>, &via_signed_bits<24, float>},
    {"uint24", 0, 16777215, &via_unsigned_bits<24, double>, &via_unsigned_bits<24, float>},
    cast_width<std::int32_t>("int32"),
    cast_width<std::uint32_t>("uint32"),
    {"int32 (bits)", INT32_MIN, INT32_MAX, &via_signed_bits<32, double>,
     &via_signed_bits<32, float>},
    {"uint32 (bits)", 0, UINT32_MAX, &via_unsigned_bits<32, double>, &via_unsigned_bits<32, float>},
    cast_width<std::int64_t>("int64"),
};

template <class F>
bool check(const Width& w, F x) {
  Guarded<std::int64_t> got{};
  if constexpr (std::is_same_v<F, float>) {
    got = w.from_float(x);
  } else {
    got = w.from_double(x);
  }
  const Guarded<std::int64_t> want = reference(x, w.lo, w.hi);
  const Guarded<std::int64_t> generic = saturate_to_range(x, w.lo, w.hi);
  if (got.value == want.value && got.intervened == want.intervened &&
      generic.value == want.value && generic.intervened == want.intervened) {
    return true;
  }
  ADD_FAILURE() << w.name << " from " << (std::is_same_v<F, float> ? "float " : "double ")
                << std::hexfloat << static_cast<double>(x) << std::defaultfloat << ": got "
                << got.value << "/" << got.intervened << " want " << want.value << "/"
                << want.intervened;
  return false;
}

// ---- compile time -------------------------------------------------------------------------

static_assert(saturate_cast<std::int16_t>(32767.49).value == 32767);
static_assert(saturate_cast<std::int16_t>(32767.5).intervened);
static_assert(saturate_cast<std::int16_t>(-2.5).value == -3);  // ties away from zero
static_assert(saturate_cast<std::uint8_t>(-0.5).intervened);
static_assert(!saturate_cast<std::uint8_t>(-0.49).intervened);
static_assert(saturate_signed_bits<14>(1e9).value == 8191);
static_assert(saturate_unsigned_bits<24>(-1.0F).value == 0);
static_assert(saturate_to_range(std::numeric_limits<double>::quiet_NaN(), 5, 9).value == 5);
static_assert(kSignedBitsMin<14> == -8192 && kSignedBitsMax<24> == 8388607 &&
              kUnsignedBitsMax<24> == 16777215);

// ---- named edge cases for every width -----------------------------------------------------

TEST(SaturateEdge, SpecialsAndRangeBoundariesEveryWidth) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const Width& w : kWidths) {
    SCOPED_TRACE(w.name);
    // NaN -> 0 (0 is in every range here), flagged; +-Inf -> limits, flagged.
    EXPECT_EQ(w.from_double(std::numeric_limits<double>::quiet_NaN()).value, 0);
    EXPECT_TRUE(w.from_double(std::numeric_limits<double>::quiet_NaN()).intervened);
    EXPECT_TRUE(w.from_float(-std::numeric_limits<float>::quiet_NaN()).intervened);
    EXPECT_EQ(w.from_double(kInf).value, w.hi);
    EXPECT_TRUE(w.from_double(kInf).intervened);
    EXPECT_EQ(w.from_double(-kInf).value, w.lo);
    EXPECT_EQ(w.from_float(std::numeric_limits<float>::infinity()).value, w.hi);
    EXPECT_EQ(w.from_float(-std::numeric_limits<float>::infinity()).value, w.lo);
    // Denormals and signed zero give 0, no intervention.
    for (double x : {std::numeric_limits<double>::denorm_min(),
                     -std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(),
                     0.0, -0.0}) {
      EXPECT_TRUE(check(w, x)) << x;
      EXPECT_EQ(w.from_double(x).value, 0);
      EXPECT_FALSE(w.from_double(x).intervened);
    }
    EXPECT_TRUE(check(w, std::numeric_limits<float>::denorm_min()));
    EXPECT_TRUE(check(w, -std::numeric_limits<float>::denorm_min()));
    // One ulp inside and outside each end of the range, where the range is exact in double:
    // inputs in (lo - 0.5, hi + 0.5) are accepted, the ties at the ends saturate.
    if (w.hi < (std::int64_t{1} << 52)) {
      const double hi_out = static_cast<double>(w.hi) + 0.5;
      const double lo_out = static_cast<double>(w.lo) - 0.5;
      EXPECT_EQ(w.from_double(hi_out).value, w.hi);
      EXPECT_TRUE(w.from_double(hi_out).intervened);
      EXPECT_EQ(w.from_double(std::nextafter(hi_out, 0.0)).value, w.hi);
      EXPECT_FALSE(w.from_double(std::nextafter(hi_out, 0.0)).intervened);
      EXPECT_EQ(w.from_double(lo_out).value, w.lo);
      EXPECT_TRUE(w.from_double(lo_out).intervened);
      EXPECT_EQ(w.from_double(std::nextafter(lo_out, 0.0)).value, w.lo);
      EXPECT_FALSE(w.from_double(std::nextafter(lo_out, 0.0)).intervened);
      EXPECT_FALSE(w.from_double(static_cast<double>(w.hi)).intervened);
      EXPECT_FALSE(w.from_double(static_cast<double>(w.lo)).intervened);
      EXPECT_TRUE(w.from_double(static_cast<double>(w.hi) + 1.0).intervened);
      EXPECT_TRUE(w.from_double(static_cast<double>(w.lo) - 1.0).intervened);
    }
    for (double x : {1e300, -1e300, std::numeric_limits<double>::max(),
                     std::numeric_limits<double>::lowest(), 0x1p63, -0x1p63, 0x1p64}) {
      EXPECT_TRUE(check(w, x)) << x;
    }
    for (float x : {std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest(),
                    0x1p31F, -0x1p31F, 0x1p32F, 0x1p24F, -0x1p24F, 0x1p63F, -0x1p63F}) {
      EXPECT_TRUE(check(w, x)) << x;
    }
  }
}

TEST(SaturateEdge, Int64LimitsAreExactlyHandled) {
  // 2^63 is one past INT64_MAX; the double just below it is 2^63 - 1024.
  const auto at = saturate_to_range(0x1p63, INT64_MIN, INT64_MAX);
  EXPECT_EQ(at.value, INT64_MAX);
  EXPECT_TRUE(at.intervened);
  const auto below = saturate_to_range(std::nextafter(0x1p63, 0.0), INT64_MIN, INT64_MAX);
  EXPECT_EQ(below.value, INT64_MAX - 1023);
  EXPECT_FALSE(below.intervened);
  const auto lo = saturate_to_range(-0x1p63, INT64_MIN, INT64_MAX);
  EXPECT_EQ(lo.value, INT64_MIN);
  EXPECT_FALSE(lo.intervened);
  EXPECT_TRUE(saturate_to_range(std::nextafter(-0x1p63, -1e300), INT64_MIN, INT64_MAX).intervened);
  // Bounds that are not representable in double are still honoured exactly.
  const std::int64_t odd_hi = (std::int64_t{1} << 60) + 1;
  EXPECT_EQ(saturate_to_range(0x1p61, 0, odd_hi).value, odd_hi);
  EXPECT_EQ(saturate_to_range(0x1p60, 0, odd_hi).value, std::int64_t{1} << 60);
  EXPECT_FALSE(saturate_to_range(0x1p60, 0, odd_hi).intervened);
}

TEST(SaturateEdge, NanGoesToTheLimitNearestZeroWhenZeroIsOutside) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(saturate_to_range(nan, 10, 20).value, 10);
  EXPECT_EQ(saturate_to_range(nan, -20, -10).value, -10);
  EXPECT_TRUE(saturate_to_range(nan, -20, -10).intervened);
  EXPECT_EQ(saturate_to_range(static_cast<float>(nan), 10, 20).value, 10);
}

TEST(SaturateEdge, IntegerAndFloatArgumentsPickTheRightOverload) {
  // Integer arguments keep compiling (through the double overload).
  EXPECT_EQ(saturate_cast<std::int16_t>(40000).value, 32767);
  EXPECT_EQ(saturate_signed_bits<14>(-9000).value, -8192);
  EXPECT_EQ(saturate_unsigned_bits<24>(std::int32_t{-1}).value, 0U);
  // A float argument takes the float overload and gives the same result as the double one.
  EXPECT_EQ(saturate_cast<std::int8_t>(127.5F).value, 127);
  EXPECT_TRUE(saturate_cast<std::int8_t>(127.5F).intervened);
  EXPECT_EQ(saturate_cast<std::int8_t>(-128.49F).value, -128);
  EXPECT_FALSE(saturate_cast<std::int8_t>(-128.49F).intervened);
}

// ---- exhaustive ---------------------------------------------------------------------------

// Every integer of the 16-bit widths and beyond, with the rounding boundaries on either side:
// v, v +- 0.5 (ties) and one ulp either side of each tie, in double and in float.
TEST(SaturateExhaustive, Every16BitIntegerAndItsRoundingBoundaries) {
  const Width* widths[] = {&kWidths[0], &kWidths[1], &kWidths[2], &kWidths[3], &kWidths[4]};
  for (std::int32_t v = -40000; v <= 70000; ++v) {
    const double d = static_cast<double>(v);
    const double xs[] = {d,
                         d + 0.5,
                         d - 0.5,
                         std::nextafter(d + 0.5, -1e9),
                         std::nextafter(d + 0.5, 1e9),
                         std::nextafter(d - 0.5, -1e9),
                         std::nextafter(d - 0.5, 1e9)};
    for (const Width* w : widths) {
      for (const double x : xs) {
        if (!check(*w, x)) return;
      }
      for (const double x : xs) {
        const float f = static_cast<float>(x);  // d +- 0.5 exact; neighbours rounded to float
        if (!check(*w, f) || !check(*w, std::nextafter(f, -1e9F)) ||
            !check(*w, std::nextafter(f, 1e9F))) {
          return;
        }
      }
    }
  }
}

// Every float whose top 16 bits (sign, exponent, 7 significand bits) vary, with five
// low-half patterns: all NaN classes, both infinities, denormals, zeros and every binade.
TEST(SaturateExhaustive, EveryFloatTopHalfEveryWidth) {
  const std::uint32_t lows[] = {0x0000, 0x0001, 0x7FFF, 0x8000, 0xFFFF};
  for (std::uint32_t hi = 0; hi <= 0xFFFF; ++hi) {
    for (const std::uint32_t lo : lows) {
      const float x = std::bit_cast<float>((hi << 16) | lo);
      for (const Width& w : kWidths) {
        if (!check(w, x)) return;
      }
    }
  }
}

// Same for double: the top 16 bits (sign, exponent, 4 significand bits), low bits patterned.
TEST(SaturateExhaustive, EveryDoubleTopSixteenBitsEveryWidth) {
  const std::uint64_t lows[] = {0, 1, 0x0000'7FFF'FFFF'FFFF, 0x0000'8000'0000'0000,
                                0x0000'FFFF'FFFF'FFFF};
  for (std::uint64_t hi = 0; hi <= 0xFFFF; ++hi) {
    for (const std::uint64_t lo : lows) {
      const double x = std::bit_cast<double>((hi << 48) | lo);
      for (const Width& w : kWidths) {
        if (!check(w, x)) return;
      }
    }
  }
}

// ---- randomized ---------------------------------------------------------------------------

TEST(SaturateRandom, DoublesNearEveryLimit) {
  std::mt19937_64 rng = test::seeded_rng();
  const std::uint64_t cases = test::test_cases();
  for (std::uint64_t i = 0; i < cases; ++i) {
    const Width& w = kWidths[rng() % std::size(kWidths)];
    const std::uint64_t pick = rng();
    double x = 0.0;
    switch (pick % 4) {
      case 0:  // any bit pattern
        x = std::bit_cast<double>(rng());
        break;
      case 1:  // within +-4 of the upper limit, quarter steps and random fractions
        x = static_cast<double>(w.hi) + std::ldexp(static_cast<double>(rng() % 33) - 16.0, -2);
        break;
      case 2:
        x = static_cast<double>(w.lo) + std::ldexp(static_cast<double>(rng() % 33) - 16.0, -2);
        break;
      default:  // uniform over a little more than the range
        x = std::uniform_real_distribution<double>(static_cast<double>(w.lo) * 1.25 - 2.0,
                                                   static_cast<double>(w.hi) * 1.25 + 2.0)(rng);
        break;
    }
    // Narrow to float only where that is defined (a finite double beyond FLT_MAX is UB).
    const bool fits_float = !(std::fabs(x) > static_cast<double>(std::numeric_limits<float>::max())) ||
                            std::isinf(x);
    if (!check(w, x) || (fits_float && !check(w, static_cast<float>(x)))) {
      FAIL() << "case " << i << "; replay with WINDHOVER_SEED=" << test::test_seed();
    }
  }
}

}  // namespace
}  // namespace windhover::math
