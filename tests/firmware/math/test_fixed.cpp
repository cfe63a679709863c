// Tests of firmware/math/fixed.hpp: exhaustive over every 8- and 16-bit value where the
// domain allows it, randomized (seeded, replayable) against an exact 128-bit reference for the
// 32-bit formats, and the named edge cases.
#include "firmware/math/fixed.hpp"  // first: the header must be self-contained

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "tests/firmware/math/seed.hpp"

namespace windhover::math {
namespace {

__extension__ typedef __int128 i128;

// ---- exact reference --------------------------------------------------------------------

/// n / d rounded to nearest, ties away from zero, by the textbook remainder test; d != 0.
constexpr i128 ref_round_div(i128 n, i128 d) {
  i128 q = n / d;
  const i128 r = n - q * d;
  const i128 ar = r < 0 ? -r : r;
  const i128 ad = d < 0 ? -d : d;
  if (2 * ar >= ad) q += ((n < 0) == (d < 0)) ? 1 : -1;
  return q;
}

/// True when r is n/d rounded to nearest with ties away from zero: |r*d - n| <= |d|/2 and, on
/// a tie, |r*d| > |n|. An independent check of the implementation and of ref_round_div.
constexpr bool is_nearest_away(i128 r, i128 n, i128 d) {
  const i128 err2 = 2 * (r * d - n);
  const i128 ae = err2 < 0 ? -err2 : err2;
  const i128 ad = d < 0 ? -d : d;
  if (ae > ad) return false;
  if (ae < ad) return true;
  const i128 rd = r * d;
  return (rd < 0 ? -rd : rd) > (n < 0 ? -n : n);
}

struct Expected {
  i128 raw;
  bool intervened;
};

template <class T>
constexpr Expected ref_saturate(i128 v) {
  if (v > T::kRawMax) return {T::kRawMax, true};
  if (v < T::kRawMin) return {T::kRawMin, true};
  return {v, false};
}

enum class Op { kAdd, kSub, kMul, kDiv };

template <class T>
constexpr Expected reference(Op op, i128 a, i128 b) {
  const i128 one = i128{1} << T::kFracBits;
  switch (op) {
    case Op::kAdd:
      return ref_saturate<T>(a + b);
    case Op::kSub:
      return ref_saturate<T>(a - b);
    case Op::kMul:
      return ref_saturate<T>(ref_round_div(a * b, one));
    case Op::kDiv:
      if (b == 0) return {a > 0 ? T::kRawMax : (a < 0 ? T::kRawMin : 0), true};
      return ref_saturate<T>(ref_round_div(a * one, b));
  }
  return {0, true};
}

template <class T>
Guarded<T> apply(Op op, T a, T b) {
  switch (op) {
    case Op::kAdd:
      return T::add(a, b);
    case Op::kSub:
      return T::sub(a, b);
    case Op::kMul:
      return T::mul(a, b);
    case Op::kDiv:
      return T::div(a, b);
  }
  return {T{}, true};
}

template <class T>
T apply_operator(Op op, T a, T b) {
  switch (op) {
    case Op::kAdd:
      return a + b;
    case Op::kSub:
      return a - b;
    case Op::kMul:
      return a * b;
    case Op::kDiv:
      return a / b;
  }
  return T{};
}

const char* op_name(Op op) {
  switch (op) {
    case Op::kAdd:
      return "add";
    case Op::kSub:
      return "sub";
    case Op::kMul:
      return "mul";
    case Op::kDiv:
      return "div";
  }
  return "?";
}

/// Checks one binary operation against the reference; returns false (after one gtest
/// failure naming the operands) on a mismatch.
template <class T>
bool check_binary(Op op, typename T::storage_type ra, typename T::storage_type rb) {
  const T a = T::from_raw(ra);
  const T b = T::from_raw(rb);
  const Guarded<T> got = apply(op, a, b);
  const Expected want = reference<T>(op, ra, rb);
  bool ok = i128{got.value.raw()} == want.raw && got.intervened == want.intervened &&
            apply_operator(op, a, b) == got.value;
  const i128 one = i128{1} << T::kFracBits;
  if (ok && !got.intervened && op == Op::kMul) {
    ok = is_nearest_away(got.value.raw(), i128{ra} * rb, one);
  }
  if (ok && !got.intervened && op == Op::kDiv) {
    ok = is_nearest_away(got.value.raw(), i128{ra} * one, rb);
  }
  if (!ok) {
    ADD_FAILURE() << op_name(op) << "(raw " << static_cast<long long>(ra) << ", raw "
                  << static_cast<long long>(rb) << ") in Q" << T::kIntBits << "."
                  << T::kFracBits << ": got raw " << static_cast<long long>(got.value.raw())
                  << " intervened " << got.intervened << ", want raw "
                  << static_cast<long long>(want.raw) << " intervened " << want.intervened;
  }
  return ok;
}

constexpr Op kOps[] = {Op::kAdd, Op::kSub, Op::kMul, Op::kDiv};

// ---- compile-time facts -----------------------------------------------------------------

static_assert(q15::kMinValue == -1.0 && q15::kMaxValue == 1.0 - 0x1p-15);
static_assert(q31::kMinValue == -1.0 && q31::kMaxValue == 1.0 - 0x1p-31);
static_assert(q16_16::kMinValue == -32768.0 && q16_16::kMaxValue == 32768.0 - 0x1p-16);
static_assert(q15::kResolution == 0x1p-15 && q31::kResolution == 0x1p-31 &&
              q16_16::kResolution == 0x1p-16);
static_assert(std::is_same_v<q15::storage_type, std::int16_t> &&
              std::is_same_v<q31::storage_type, std::int32_t> &&
              std::is_same_v<q16_16::storage_type, std::int32_t>);
// Everything is usable in constant expressions.
static_assert((q15(0.5) * q15(0.5)).raw() == 0x2000);
static_assert(q16_16::div(q16_16(1.0), q16_16(3.0)).value.raw() == 21845);  // 65536/3 = 21845.3
static_assert(q31::mul(q31::min(), q31::min()).intervened);
static_assert(q15::from_double(0.25).value.to_double() == 0.25);
static_assert(q15::from_float(-0.25F).value.to_float() == -0.25F);

// fixed_policy strings, checked against the behaviour they describe.
TEST(FixedPolicy, StatementsMatchBehaviour) {
  EXPECT_EQ(fixed_policy::kRounding, "to nearest, ties away from zero");
  // Ties: eps * 0.5 is exactly half an ulp, goes away from zero on both sides.
  EXPECT_EQ((q15::epsilon() * q15(0.5)).raw(), 1);
  EXPECT_EQ((-q15::epsilon() * q15(0.5)).raw(), -1);
  // Just below a tie goes to nearest (towards zero here).
  EXPECT_EQ((q15::epsilon() * q15::from_raw(0x3FFF)).raw(), 0);
  EXPECT_EQ(q16_16::div(q16_16::epsilon(), q16_16(2.0)).value.raw(), 1);   // 0.5 ulp -> 1
  EXPECT_EQ(q16_16::div(-q16_16::epsilon(), q16_16(2.0)).value.raw(), -1);  // -0.5 ulp -> -1
  EXPECT_EQ(q15::from_double(0.5 * 0x1p-15).value.raw(), 1);
  EXPECT_EQ(q15::from_double(-0.5 * 0x1p-15).value.raw(), -1);
  // Division by zero and negation as documented.
  EXPECT_EQ(fixed_policy::kDivByZero, "x/0 gives max for x > 0, min for x < 0, 0 for 0/0; flagged");
  EXPECT_EQ(fixed_policy::kNegation, "-min saturates to max; flagged");
  // to_float: exact for 16-bit storage (exhaustive test below), rounded for Q31.
  EXPECT_EQ(q31::from_raw(0x7FFFFFFF).to_float(), 1.0F);  // nearest float to 1 - 2^-31
}

// ---- named edge cases -------------------------------------------------------------------

TEST(FixedEdge, MostNegativeTimesMostNegativeSaturates) {
  // -1 x -1 = +1 is one ulp above the range of every Q0.n format.
  const auto q15_r = q15::mul(q15::min(), q15::min());
  EXPECT_EQ(q15_r.value, q15::max());
  EXPECT_TRUE(q15_r.intervened);
  EXPECT_EQ(q15(-1.0) * q15(-1.0), q15::max());
  const auto q31_r = q31::mul(q31::min(), q31::min());
  EXPECT_EQ(q31_r.value, q31::max());
  EXPECT_TRUE(q31_r.intervened);
  const auto q16_r = q16_16::mul(q16_16::min(), q16_16::min());
  EXPECT_EQ(q16_r.value, q16_16::max());
  EXPECT_TRUE(q16_r.intervened);
  // min x max is representable: -(1 - 2^-15).
  const auto mm = q15::mul(q15::min(), q15::max());
  EXPECT_EQ(mm.value.raw(), -32767);
  EXPECT_FALSE(mm.intervened);
  // min x -eps = 2^-15 in Q15, exact.
  EXPECT_EQ(q15::mul(q15::min(), -q15::epsilon()).value.raw(), 1);
}

TEST(FixedEdge, DivisionByZero) {
  for (const auto& [num, want] :
       {std::pair{q31(0.5), q31::max()}, std::pair{q31(-0.5), q31::min()},
        std::pair{q31::epsilon(), q31::max()}, std::pair{q31{}, q31{}}}) {
    const auto r = q31::div(num, q31{});
    EXPECT_EQ(r.value, want);
    EXPECT_TRUE(r.intervened);
  }
  EXPECT_EQ(q15(0.25) / q15{}, q15::max());
  EXPECT_EQ(q16_16(-3.0) / q16_16{}, q16_16::min());
  EXPECT_TRUE(q16_16::div(q16_16{}, q16_16{}).intervened);
}

TEST(FixedEdge, DivisionByTinyAndByMinusOne) {
  // min / -eps = +2^15 (Q15) saturates; min / min = 1 saturates (1 is not in Q0.n).
  EXPECT_EQ(q15::div(q15::min(), -q15::epsilon()).value, q15::max());
  EXPECT_TRUE(q15::div(q15::min(), -q15::epsilon()).intervened);
  EXPECT_EQ(q31::div(q31::min(), q31::min()).value, q31::max());
  EXPECT_TRUE(q31::div(q31::min(), q31::min()).intervened);
  // Q16.16: min / -1 = 32768 saturates; min / 1 = min exact.
  EXPECT_EQ(q16_16::div(q16_16::min(), q16_16(-1.0)).value, q16_16::max());
  EXPECT_TRUE(q16_16::div(q16_16::min(), q16_16(-1.0)).intervened);
  EXPECT_FALSE(q16_16::div(q16_16::min(), q16_16(1.0)).intervened);
  // Small / big underflows to 0 without intervention (rounding, not saturation).
  EXPECT_EQ(q16_16::div(q16_16::epsilon(), q16_16(30000.0)).value, q16_16{});
  EXPECT_FALSE(q16_16::div(q16_16::epsilon(), q16_16(30000.0)).intervened);
}

TEST(FixedEdge, NegationAndAbsOfMostNegative) {
  EXPECT_EQ(q15::neg(q15::min()).value, q15::max());
  EXPECT_TRUE(q15::neg(q15::min()).intervened);
  EXPECT_EQ(-q31::min(), q31::max());
  EXPECT_EQ(q16_16::abs(q16_16::min()).value, q16_16::max());
  EXPECT_TRUE(q16_16::abs(q16_16::min()).intervened);
  EXPECT_EQ(-q31::max(), q31::from_raw(-0x7FFFFFFF));
  EXPECT_FALSE(q31::neg(q31::max()).intervened);
}

TEST(FixedEdge, AddSubOneUlpOutside) {
  EXPECT_EQ(q31::add(q31::max(), q31::epsilon()).value, q31::max());
  EXPECT_TRUE(q31::add(q31::max(), q31::epsilon()).intervened);
  EXPECT_EQ(q31::sub(q31::min(), q31::epsilon()).value, q31::min());
  EXPECT_TRUE(q31::sub(q31::min(), q31::epsilon()).intervened);
  EXPECT_FALSE(q31::add(q31::max() - q31::epsilon(), q31::epsilon()).intervened);
  EXPECT_EQ(q16_16::max() + q16_16::max(), q16_16::max());
  EXPECT_EQ(q16_16::min() + q16_16::min(), q16_16::min());
  EXPECT_EQ(q16_16::max() - q16_16::min(), q16_16::max());
  EXPECT_EQ(q16_16::min() - q16_16::max(), q16_16::min());
  EXPECT_EQ(q16_16::min() + q16_16::max(), -q16_16::epsilon());
}

template <class T>
void check_float_specials() {
  SCOPED_TRACE(testing::Message() << "Q" << T::kIntBits << "." << T::kFracBits);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    double x;
    typename T::storage_type raw;
    bool intervened;
  };
  const Case cases[] = {
      {kNan, 0, true},
      {-kNan, 0, true},
      {kInf, T::kRawMax, true},
      {-kInf, T::kRawMin, true},
      {std::numeric_limits<double>::denorm_min(), 0, false},
      {-std::numeric_limits<double>::denorm_min(), 0, false},
      {std::numeric_limits<double>::min(), 0, false},
      {-0.0, 0, false},
      {1e300, T::kRawMax, true},
      {-1e300, T::kRawMin, true},
      {std::numeric_limits<double>::max(), T::kRawMax, true},
      {std::numeric_limits<double>::lowest(), T::kRawMin, true},
      // The range boundaries, and the first value outside that the rounding cannot absorb.
      {T::kMaxValue, T::kRawMax, false},
      {T::kMinValue, T::kRawMin, false},
      {std::nextafter(T::kMaxValue + 0.5 * T::kResolution, 0.0), T::kRawMax, false},
      {T::kMaxValue + 0.5 * T::kResolution, T::kRawMax, true},
      {std::nextafter(T::kMinValue - 0.5 * T::kResolution, 0.0), T::kRawMin, false},
      {T::kMinValue - 0.5 * T::kResolution, T::kRawMin, true},
      {std::nextafter(T::kMaxValue, kInf), T::kRawMax, false},   // one double ulp outside
      {std::nextafter(T::kMinValue, -kInf), T::kRawMin, false},  // (absorbed by rounding)
  };
  for (const Case& c : cases) {
    const auto g = T::from_double(c.x);
    EXPECT_EQ(g.value.raw(), c.raw) << "x = " << c.x;
    EXPECT_EQ(g.intervened, c.intervened) << "x = " << c.x;
  }
  constexpr float kInfF = std::numeric_limits<float>::infinity();
  const struct {
    float x;
    typename T::storage_type raw;
    bool intervened;
  } fcases[] = {
      {std::numeric_limits<float>::quiet_NaN(), 0, true},
      {kInfF, T::kRawMax, true},
      {-kInfF, T::kRawMin, true},
      {std::numeric_limits<float>::denorm_min(), 0, false},
      {-std::numeric_limits<float>::denorm_min(), 0, false},
      {std::numeric_limits<float>::max(), T::kRawMax, true},
      {std::numeric_limits<float>::lowest(), T::kRawMin, true},
      {static_cast<float>(T::kMinValue), T::kRawMin, false},  // powers of two, exact
      {-0.0F, 0, false},
  };
  for (const auto& c : fcases) {
    const auto g = T::from_float(c.x);
    EXPECT_EQ(g.value.raw(), c.raw) << "x = " << c.x;
    EXPECT_EQ(g.intervened, c.intervened) << "x = " << c.x;
    EXPECT_EQ(T(c.x), g.value);
  }
}

TEST(FixedEdge, ConversionSpecialsAndRangeEdges) {
  check_float_specials<q7>();
  check_float_specials<q15>();
  check_float_specials<q31>();
  check_float_specials<q8_8>();
  check_float_specials<q16_16>();
}

TEST(FixedEdge, Q31FromFloatNearOne) {
  // 1.0f is one ulp outside Q31; the largest float below 1 (1 - 2^-24) is inside.
  EXPECT_EQ(q31::from_float(1.0F).value, q31::max());
  EXPECT_TRUE(q31::from_float(1.0F).intervened);
  const float below = std::nextafter(1.0F, 0.0F);
  EXPECT_EQ(q31::from_float(below).value.raw(), 0x7FFFFF80);
  EXPECT_FALSE(q31::from_float(below).intervened);
  EXPECT_EQ(q31::from_float(-1.0F).value, q31::min());
  EXPECT_FALSE(q31::from_float(-1.0F).intervened);
  EXPECT_TRUE(q31::from_float(std::nextafter(-1.0F, -2.0F)).intervened);
}

TEST(FixedEdge, ComparisonAndDefaults) {
  EXPECT_EQ(q15{}.raw(), 0);
  EXPECT_LT(q15::min(), q15{});
  EXPECT_LT(q15{}, q15::epsilon());
  EXPECT_GT(q31::max(), q31(0.999));
  EXPECT_EQ(q16_16(1.5), q16_16::from_raw(0x18000));
  EXPECT_NE(q16_16(1.5), q16_16(1.5) + q16_16::epsilon());
  EXPECT_LE(q16_16(-2.0), q16_16(-2.0));
  q16_16 acc(1.0);
  acc += q16_16(2.0);
  acc *= q16_16(0.5);
  acc -= q16_16(0.25);
  acc /= q16_16(1.25);
  EXPECT_EQ(acc, q16_16(1.0));
}

// ---- exhaustive: every value of the 16-bit formats --------------------------------------

template <class T>
class Exhaustive16 : public ::testing::Test {};
using Formats16 = ::testing::Types<q15, q8_8, Fixed<16, 0>, Fixed<4, 12>>;
TYPED_TEST_SUITE(Exhaustive16, Formats16);

TYPED_TEST(Exhaustive16, UnaryOperationsAndConversions) {
  using T = TypeParam;
  using S = typename T::storage_type;
  constexpr int F = T::kFracBits;
  for (std::int32_t r = T::kRawMin; r <= T::kRawMax; ++r) {
    const T x = T::from_raw(static_cast<S>(r));
    // Negation and absolute value against the wide reference.
    const auto n = T::neg(x);
    const Expected en = ref_saturate<T>(-i128{r});
    ASSERT_EQ(i128{n.value.raw()}, en.raw) << r;
    ASSERT_EQ(n.intervened, en.intervened) << r;
    ASSERT_EQ(-x, n.value);
    const auto a = T::abs(x);
    const Expected ea = ref_saturate<T>(r < 0 ? -i128{r} : i128{r});
    ASSERT_EQ(i128{a.value.raw()}, ea.raw) << r;
    ASSERT_EQ(a.intervened, ea.intervened) << r;
    // to_double / to_float are exact for 16-bit storage.
    const double d = std::ldexp(static_cast<double>(r), -F);
    ASSERT_EQ(x.to_double(), d) << r;
    ASSERT_EQ(x.to_float(), static_cast<float>(d)) << r;
    ASSERT_EQ(static_cast<double>(x.to_float()), d) << r;
    // Round trips, no intervention.
    const auto back = T::from_double(d);
    ASSERT_EQ(back.value, x) << r;
    ASSERT_FALSE(back.intervened) << r;
    const auto backf = T::from_float(x.to_float());
    ASSERT_EQ(backf.value, x) << r;
    ASSERT_FALSE(backf.intervened) << r;
    // The half-way point above r (exact in float and double): ties away from zero, and one
    // ulp either side of the tie goes to the nearer neighbour.
    const double mid = std::ldexp(static_cast<double>(r) + 0.5, -F);
    const Expected up = ref_saturate<T>(i128{r} + 1);
    const Expected tie = r >= 0 ? up : Expected{r, false};
    const auto gt = T::from_double(mid);
    ASSERT_EQ(i128{gt.value.raw()}, tie.raw) << r;
    ASSERT_EQ(gt.intervened, tie.intervened) << r;
    const auto gb = T::from_double(std::nextafter(mid, -1e9));
    ASSERT_EQ(i128{gb.value.raw()}, i128{r}) << r;
    ASSERT_FALSE(gb.intervened) << r;
    const auto ga = T::from_double(std::nextafter(mid, 1e9));
    ASSERT_EQ(i128{ga.value.raw()}, up.raw) << r;
    ASSERT_EQ(ga.intervened, up.intervened) << r;
    const float midf = static_cast<float>(mid);
    ASSERT_EQ(static_cast<double>(midf), mid);
    ASSERT_EQ(T::from_float(midf).value.raw(), gt.value.raw()) << r;
    ASSERT_EQ(T::from_float(std::nextafter(midf, -1e9F)).value.raw(), r) << r;
    ASSERT_EQ(T::from_float(std::nextafter(midf, 1e9F)).value.raw(), ga.value.raw()) << r;
    // Ordering agrees with the real values.
    if (r < T::kRawMax) {
      const T next = T::from_raw(static_cast<S>(r + 1));
      ASSERT_LT(x, next);
      ASSERT_LT(x.to_double(), next.to_double());
      ASSERT_EQ((x <=> next), std::strong_ordering::less);
    }
  }
}

template <class T>
typename T::storage_type random_raw(std::mt19937_64& rng);

// Format conversion equals the exact double route (to_double is exact, from_double rounds by
// the same rule), for every value of each 16-bit source format.
template <class To, class From>
void check_from_every_value() {
  for (std::int32_t r = From::kRawMin; r <= From::kRawMax; ++r) {
    const From x = From::from_raw(static_cast<typename From::storage_type>(r));
    const auto got = To::template from<From::kIntBits, From::kFracBits>(x);
    const auto want = To::from_double(x.to_double());
    ASSERT_EQ(got.value, want.value) << r;
    ASSERT_EQ(got.intervened, want.intervened) << r;
  }
}

TEST(FixedConvert, EveryValueOfThe16BitFormats) {
  check_from_every_value<q8_8, q15>();
  check_from_every_value<q15, q8_8>();
  check_from_every_value<q7, q15>();
  check_from_every_value<q31, q15>();
  check_from_every_value<q16_16, q8_8>();
  check_from_every_value<q15, Fixed<16, 0>>();
  check_from_every_value<Fixed<16, 0>, q8_8>();
}

TEST(FixedConvert, ThirtyTwoBitSourcesRandomized) {
  std::mt19937_64 rng = test::seeded_rng();
  const std::uint64_t cases = test::test_cases() / 4;
  for (std::uint64_t i = 0; i < cases; ++i) {
    const q31 a = q31::from_raw(random_raw<q31>(rng));
    const q16_16 b = q16_16::from_raw(random_raw<q16_16>(rng));
    ASSERT_EQ(q15::from(a).value, q15::from_double(a.to_double()).value) << a.raw();
    ASSERT_EQ(q16_16::from(a).value, q16_16::from_double(a.to_double()).value) << a.raw();
    const auto bq = q15::from(b);
    const auto bd = q15::from_double(b.to_double());
    ASSERT_EQ(bq.value, bd.value) << b.raw();
    ASSERT_EQ(bq.intervened, bd.intervened) << b.raw();
    ASSERT_EQ(q31::from(b).value, q31::from_double(b.to_double()).value) << b.raw();
  }
  // Ties away from zero when fraction bits are dropped; saturation when integer bits are.
  EXPECT_EQ(q15::from(q31::from_raw(0x8000)).value.raw(), 1);    // 0.5 ulp of Q15
  EXPECT_EQ(q15::from(q31::from_raw(-0x8000)).value.raw(), -1);
  EXPECT_EQ(q15::from(q31::from_raw(0x7FFF)).value.raw(), 0);
  EXPECT_EQ(q15::from(q16_16(1.0)).value, q15::max());
  EXPECT_TRUE(q15::from(q16_16(1.0)).intervened);
  EXPECT_FALSE(q15::from(q16_16(-1.0)).intervened);
}

// ---- exhaustive: every pair of the 8-bit formats ----------------------------------------

template <class T>
class Exhaustive8 : public ::testing::Test {};
using Formats8 = ::testing::Types<q7, Fixed<4, 4>, Fixed<8, 0>>;
TYPED_TEST_SUITE(Exhaustive8, Formats8);

TYPED_TEST(Exhaustive8, BinaryOperationsEveryPair) {
  using T = TypeParam;
  using S = typename T::storage_type;
  for (const Op op : kOps) {
    for (int a = T::kRawMin; a <= T::kRawMax; ++a) {
      for (int b = T::kRawMin; b <= T::kRawMax; ++b) {
        if (!check_binary<T>(op, static_cast<S>(a), static_cast<S>(b))) return;
      }
    }
  }
}

// ---- randomized: binary operations of the 16- and 32-bit formats ------------------------

/// A raw operand: a mix of range edges, uniform raws and log-uniform magnitudes (so that
/// products and quotients do not almost always saturate).
template <class T>
typename T::storage_type random_raw(std::mt19937_64& rng) {
  using S = typename T::storage_type;
  using U = std::make_unsigned_t<S>;
  constexpr int kBits = T::kTotalBits;
  const std::uint64_t pick = rng();
  const std::uint64_t bits = rng();
  switch (pick & 7U) {
    case 0: {
      const S edges[] = {T::kRawMin, static_cast<S>(T::kRawMin + 1), static_cast<S>(-1),
                         0, 1, static_cast<S>(T::kRawMax - 1), T::kRawMax,
                         static_cast<S>(T::kOne > T::kRawMax ? 2 : T::kOne),
                         static_cast<S>(T::kOne > T::kRawMax ? -2 : -T::kOne),
                         // 0.5: times an odd raw, an exact tie for mul and div.
                         static_cast<S>(T::kOne / 2), static_cast<S>(-T::kOne / 2)};
      return edges[bits % std::size(edges)];
    }
    case 1:
    case 2:
    case 3:
      return static_cast<S>(static_cast<U>(bits));  // modular conversion, defined in C++20
    default: {
      const unsigned width = 1U + static_cast<unsigned>((pick >> 3) % kBits);  // 1..kBits
      const std::uint64_t mag = bits >> (64U - width);
      const std::int64_t v = ((pick >> 16) & 1U) ? -static_cast<std::int64_t>(mag)
                                                 : static_cast<std::int64_t>(mag);
      if (v > T::kRawMax) return T::kRawMax;
      if (v < T::kRawMin) return T::kRawMin;
      return static_cast<S>(v);
    }
  }
}

template <class T>
class RandomBinary : public ::testing::Test {};
using FormatsRandom = ::testing::Types<q15, q31, q16_16, q8_8>;
TYPED_TEST_SUITE(RandomBinary, FormatsRandom);

TYPED_TEST(RandomBinary, AgainstExactReference) {
  using T = TypeParam;
  std::mt19937_64 rng = test::seeded_rng();
  const std::uint64_t cases = test::test_cases();
  for (const Op op : kOps) {
    for (std::uint64_t i = 0; i < cases; ++i) {
      const auto a = random_raw<T>(rng);
      const auto b = random_raw<T>(rng);
      if (!check_binary<T>(op, a, b)) {
        FAIL() << "case " << i << "; replay with WINDHOVER_SEED=" << test::test_seed();
      }
    }
  }
}

TYPED_TEST(RandomBinary, AlgebraicProperties) {
  using T = TypeParam;
  std::mt19937_64 rng = test::seeded_rng();
  const std::uint64_t cases = test::test_cases() / 4;
  for (std::uint64_t i = 0; i < cases; ++i) {
    const T a = T::from_raw(random_raw<T>(rng));
    const T b = T::from_raw(random_raw<T>(rng));
    ASSERT_EQ(a + b, b + a);
    ASSERT_EQ(a * b, b * a);
    ASSERT_EQ(a <=> b, a.raw() <=> b.raw());
    // Symmetric rounding: (-a) * b == -(a * b) when nothing saturates.
    const auto na = T::neg(a);
    const auto p = T::mul(a, b);
    const auto np = T::mul(na.value, b);
    if (!na.intervened && !p.intervened && !np.intervened) {
      ASSERT_EQ(np.value, -p.value) << a.raw() << " " << b.raw();
    }
    // Adding then subtracting is exact without saturation.
    const auto s = T::add(a, b);
    if (!s.intervened) {
      ASSERT_EQ(s.value - b, a);
    }
  }
}

}  // namespace
}  // namespace windhover::math
