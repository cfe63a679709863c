// Tests of firmware/math/guarded.hpp: each guard at its edge (zero, tiny, one ulp inside and
// outside the domain, NaN, +-Inf, denormals), plus a seeded randomized property test of wrap_pi.
#include "firmware/math/guarded.hpp"  // first: the header must be self-contained

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "tests/firmware/math/seed.hpp"

namespace windhover::math {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kDenorm = std::numeric_limits<double>::denorm_min();
constexpr double kPi = 3.14159265358979323846;

static_assert(safe_div(1.0, 4.0, -1.0).value == 0.25);
static_assert(safe_div(1.0, 0.0, -1.0).intervened);
static_assert(clamp(5.0, 0.0, 1.0).value == 1.0);
static_assert(rate_limit(10.0, 0.0, 1.0).value == 1.0);

TEST(SafeDiv, NormalQuotientPassesThrough) {
  const auto g = safe_div(3.0, -4.0, 99.0);
  EXPECT_EQ(g.value, -0.75);
  EXPECT_FALSE(g.intervened);
}

TEST(SafeDiv, ZeroTinyAndDenormalDenominators) {
  for (double den : {0.0, -0.0, kDenorm, -kDenorm, 1e-300, std::nextafter(1e-12, 0.0),
                     -std::nextafter(1e-12, 0.0)}) {
    const auto g = safe_div(1.0, den, 7.0);
    EXPECT_EQ(g.value, 7.0) << den;
    EXPECT_TRUE(g.intervened) << den;
  }
  // Exactly at the threshold is accepted.
  EXPECT_FALSE(safe_div(1e-12, 1e-12, 7.0).intervened);
  EXPECT_EQ(safe_div(1e-12, 1e-12, 7.0).value, 1.0);
  // A custom threshold; a zero threshold still refuses a zero denominator.
  EXPECT_TRUE(safe_div(1.0, 0.05, 0.0, 0.1).intervened);
  EXPECT_FALSE(safe_div(1.0, 0.5, 0.0, 0.1).intervened);
  EXPECT_TRUE(safe_div(1.0, 0.0, 3.0, 0.0).intervened);
  EXPECT_EQ(safe_div(1.0, 0.0, 3.0, 0.0).value, 3.0);
  EXPECT_TRUE(safe_div(1.0, 0.0, 3.0, kNan).intervened);
  // Denormal denominator with a zero threshold: the quotient overflows, so the fallback.
  EXPECT_TRUE(safe_div(1.0, kDenorm, 3.0, 0.0).intervened);
}

TEST(SafeDiv, NonFiniteInputsAndOverflow) {
  for (auto [num, den] : {std::pair{kNan, 1.0}, std::pair{1.0, kNan}, std::pair{kInf, 1.0},
                          std::pair{1.0, kInf}, std::pair{-kInf, -kInf}, std::pair{1e300, 1e-10},
                          std::pair{-1e300, 1e-10}}) {
    const auto g = safe_div(num, den, -5.0);
    EXPECT_EQ(g.value, -5.0) << num << "/" << den;
    EXPECT_TRUE(g.intervened) << num << "/" << den;
  }
  // A denormal numerator is an ordinary value.
  EXPECT_FALSE(safe_div(kDenorm, 1.0, 0.0).intervened);
  EXPECT_EQ(safe_div(kDenorm, 1.0, 0.0).value, kDenorm);
}

TEST(Clamp, InsideEdgesOutsideAndNan) {
  EXPECT_EQ(clamp(0.5, 0.0, 1.0).value, 0.5);
  EXPECT_FALSE(clamp(0.5, 0.0, 1.0).intervened);
  EXPECT_FALSE(clamp(1.0, 0.0, 1.0).intervened);
  EXPECT_FALSE(clamp(0.0, 0.0, 1.0).intervened);
  EXPECT_TRUE(clamp(std::nextafter(1.0, 2.0), 0.0, 1.0).intervened);
  EXPECT_EQ(clamp(std::nextafter(1.0, 2.0), 0.0, 1.0).value, 1.0);
  EXPECT_TRUE(clamp(std::nextafter(0.0, -1.0), 0.0, 1.0).intervened);
  EXPECT_EQ(clamp(kInf, -2.0, 2.0).value, 2.0);
  EXPECT_EQ(clamp(-kInf, -2.0, 2.0).value, -2.0);
  EXPECT_EQ(clamp(kNan, -2.0, 4.0).value, 1.0);
  EXPECT_TRUE(clamp(kNan, -2.0, 4.0).intervened);
  // The midpoint of a huge range does not overflow; unbounded sides fall back to a bound.
  const double big = std::numeric_limits<double>::max();
  EXPECT_EQ(clamp(kNan, big, big).value, big);
  EXPECT_EQ(clamp(kNan, 0.0, kInf).value, 0.0);
  EXPECT_EQ(clamp(kNan, -kInf, 3.0).value, 3.0);
  EXPECT_EQ(clamp(kNan, -kInf, kInf).value, 0.0);
}

TEST(SafeAsinAcos, DomainEdges) {
  EXPECT_EQ(safe_asin(1.0).value, std::asin(1.0));
  EXPECT_FALSE(safe_asin(1.0).intervened);
  EXPECT_FALSE(safe_asin(-1.0).intervened);
  EXPECT_FALSE(safe_asin(std::nextafter(1.0, 0.0)).intervened);
  EXPECT_TRUE(safe_asin(std::nextafter(1.0, 2.0)).intervened);
  EXPECT_EQ(safe_asin(std::nextafter(1.0, 2.0)).value, std::asin(1.0));
  EXPECT_EQ(safe_asin(std::nextafter(-1.0, -2.0)).value, std::asin(-1.0));
  EXPECT_EQ(safe_asin(kInf).value, std::asin(1.0));
  EXPECT_TRUE(safe_asin(-kInf).intervened);
  EXPECT_EQ(safe_asin(kNan).value, 0.0);
  EXPECT_TRUE(safe_asin(kNan).intervened);
  EXPECT_EQ(safe_asin(kDenorm).value, kDenorm);
  EXPECT_FALSE(safe_asin(kDenorm).intervened);

  EXPECT_EQ(safe_acos(1.0).value, 0.0);
  EXPECT_FALSE(safe_acos(-1.0).intervened);
  EXPECT_TRUE(safe_acos(std::nextafter(1.0, 2.0)).intervened);
  EXPECT_EQ(safe_acos(std::nextafter(1.0, 2.0)).value, 0.0);
  EXPECT_EQ(safe_acos(std::nextafter(-1.0, -2.0)).value, std::acos(-1.0));
  EXPECT_EQ(safe_acos(-kInf).value, std::acos(-1.0));
  EXPECT_EQ(safe_acos(kNan).value, std::acos(0.0));
  EXPECT_TRUE(safe_acos(kNan).intervened);
  for (double x = -1.0; x <= 1.0; x += 1.0 / 64) {
    EXPECT_FALSE(safe_asin(x).intervened);
    EXPECT_FALSE(std::isnan(safe_acos(x).value));
  }
}

TEST(SafeSqrt, NegativeNanInfDenormal) {
  EXPECT_EQ(safe_sqrt(4.0).value, 2.0);
  EXPECT_FALSE(safe_sqrt(0.0).intervened);
  EXPECT_FALSE(safe_sqrt(-0.0).intervened);  // sqrt(-0) = -0, exact
  EXPECT_EQ(safe_sqrt(-0.0).value, 0.0);
  for (double x : {-kDenorm, -1e-300, -1.0, -kInf, kNan}) {
    EXPECT_EQ(safe_sqrt(x).value, 0.0) << x;
    EXPECT_TRUE(safe_sqrt(x).intervened) << x;
  }
  EXPECT_EQ(safe_sqrt(kInf).value, kInf);
  EXPECT_FALSE(safe_sqrt(kInf).intervened);
  EXPECT_EQ(safe_sqrt(kDenorm).value, std::sqrt(kDenorm));
  EXPECT_FALSE(safe_sqrt(kDenorm).intervened);
}

TEST(WrapPi, EdgesOfTheHalfOpenRange) {
  EXPECT_EQ(wrap_pi(0.0).value, 0.0);
  EXPECT_FALSE(wrap_pi(-kPi).intervened);
  EXPECT_EQ(wrap_pi(-kPi).value, -kPi);
  EXPECT_FALSE(wrap_pi(std::nextafter(kPi, 0.0)).intervened);
  EXPECT_TRUE(wrap_pi(kPi).intervened);
  EXPECT_EQ(wrap_pi(kPi).value, -kPi);
  const auto below = wrap_pi(std::nextafter(-kPi, -4.0));
  EXPECT_TRUE(below.intervened);
  EXPECT_GE(below.value, -kPi);
  EXPECT_LT(below.value, kPi);
  EXPECT_NEAR(wrap_pi(3.0 * kPi / 2.0).value, -kPi / 2.0, 1e-15);
  EXPECT_NEAR(wrap_pi(-5.0 * kPi / 2.0).value, -kPi / 2.0, 1e-15);
  for (double x : {kNan, kInf, -kInf}) {
    EXPECT_EQ(wrap_pi(x).value, 0.0);
    EXPECT_TRUE(wrap_pi(x).intervened);
  }
  EXPECT_EQ(wrap_pi(kDenorm).value, kDenorm);
  EXPECT_FALSE(wrap_pi(kDenorm).intervened);
  const auto huge = wrap_pi(1e300);
  EXPECT_GE(huge.value, -kPi);
  EXPECT_LT(huge.value, kPi);
}

TEST(WrapPiRandom, ResultInRangeAndCongruent) {
  std::mt19937_64 rng = test::seeded_rng();
  const std::uint64_t cases = test::test_cases() / 10;
  std::uniform_real_distribution<double> wide(-1e4, 1e4);
  for (std::uint64_t i = 0; i < cases; ++i) {
    const double x = (i % 2 == 0) ? wide(rng) : std::ldexp(wide(rng), -10);
    const auto g = wrap_pi(x);
    ASSERT_GE(g.value, -kPi) << x;
    ASSERT_LT(g.value, kPi) << x;
    ASSERT_EQ(g.intervened, !(x >= -kPi && x < kPi)) << x;
    // x - g.value is a multiple of 2 pi, to the rounding of the reduction (a few ulp of x).
    const double turns = (x - g.value) / (2.0 * kPi);
    ASSERT_NEAR(turns, std::round(turns), 1e-11) << x << " replay with WINDHOVER_SEED="
                                                 << test::test_seed();
  }
}

TEST(RateLimit, StepsTargetsAndNonFinite) {
  EXPECT_EQ(rate_limit(0.5, 0.0, 1.0).value, 0.5);
  EXPECT_FALSE(rate_limit(0.5, 0.0, 1.0).intervened);
  EXPECT_FALSE(rate_limit(1.0, 0.0, 1.0).intervened);  // exactly max_step
  EXPECT_EQ(rate_limit(5.0, 0.0, 1.0).value, 1.0);
  EXPECT_TRUE(rate_limit(5.0, 0.0, 1.0).intervened);
  EXPECT_EQ(rate_limit(-5.0, 0.0, 1.0).value, -1.0);
  EXPECT_TRUE(rate_limit(-5.0, 0.0, 1.0).intervened);
  EXPECT_EQ(rate_limit(kNan, 2.0, 1.0).value, 2.0);
  EXPECT_TRUE(rate_limit(kInf, 2.0, 1.0).intervened);
  EXPECT_EQ(rate_limit(3.0, kNan, 1.0).value, 3.0);  // a non-finite previous is not kept
  EXPECT_TRUE(rate_limit(3.0, kInf, 1.0).intervened);
  EXPECT_EQ(rate_limit(3.0, 2.0, -1.0).value, 2.0);  // negative step counts as 0
  EXPECT_TRUE(rate_limit(3.0, 2.0, -1.0).intervened);
  EXPECT_EQ(rate_limit(3.0, 2.0, kNan).value, 2.0);
  EXPECT_EQ(rate_limit(3.0, 2.0, kInf).value, 3.0);
  EXPECT_FALSE(rate_limit(3.0, 2.0, kInf).intervened);
  EXPECT_FALSE(rate_limit(2.0, 2.0, 0.0).intervened);
}

TEST(Counted, CountsInterventionsAndSaturates) {
  std::uint32_t n = 0;
  EXPECT_EQ(counted(safe_div(1.0, 2.0, 0.0), n), 0.5);
  EXPECT_EQ(n, 0U);
  EXPECT_EQ(counted(safe_div(1.0, 0.0, 9.0), n), 9.0);
  EXPECT_EQ(counted(safe_asin(2.0), n), std::asin(1.0));
  EXPECT_EQ(n, 2U);
  n = std::numeric_limits<std::uint32_t>::max();
  (void)counted(safe_sqrt(-1.0), n);
  EXPECT_EQ(n, std::numeric_limits<std::uint32_t>::max());
}

}  // namespace
}  // namespace windhover::math
