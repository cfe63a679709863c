// Saturating conversions from floating point to integers, free of undefined behaviour.
//
// Converting an out-of-range or non-finite double to an integer is undefined behaviour in C++;
// these functions never do it. Rounding: to nearest, ties away from zero. Out-of-range values
// saturate to the nearest limit; NaN maps to 0 (or, if 0 is outside the range, to the limit
// nearest 0); +Inf / -Inf to the upper / lower limit. Every one of those cases sets
// `intervened`; rounding alone does not. So for an integer range [lo, hi] the inputs accepted
// without intervention are exactly (lo - 0.5, hi + 0.5), and a denormal or -0.0 gives 0.
//
// Every function is constexpr and has a float overload that does no double arithmetic (for
// targets with a single-precision FPU only). Calls with an integer argument keep using the
// double overload.
#pragma once

#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "firmware/math/guarded.hpp"

namespace windhover::math {

namespace detail {

/// round(x) saturated to [lo, hi], for float or double; lo <= hi, any int64 values.
template <std::floating_point F>
constexpr Guarded<std::int64_t> round_saturate(F x, std::int64_t lo, std::int64_t hi) noexcept {
  if (x != x) return {0 < lo ? lo : (0 > hi ? hi : 0), true};  // NaN
  // 2^63 is exact in float and double. Inside [-2^63, 2^63) truncation to int64 is defined.
  constexpr F kTwo63 = static_cast<F>(9223372036854775808.0);
  if (x >= kTwo63) return {hi, true};
  if (x < -kTwo63) return {lo, true};
  std::int64_t t = static_cast<std::int64_t>(x);  // toward zero
  // x - t is exact: below 2^(digits-1) the fraction fits in the significand, above it is 0.
  const F frac = x - static_cast<F>(t);
  if (frac >= static_cast<F>(0.5)) {
    ++t;  // t < 2^52 here, no overflow
  } else if (frac <= static_cast<F>(-0.5)) {
    --t;
  }
  if (t < lo) return {lo, true};
  if (t > hi) return {hi, true};
  return {t, false};
}

}  // namespace detail

/// round(x) saturated to [lo, hi]; lo <= hi (any int64 values).
constexpr Guarded<std::int64_t> saturate_to_range(double x, std::int64_t lo,
                                                  std::int64_t hi) noexcept {
  return detail::round_saturate(x, lo, hi);
}
/// Float overload: same rule, float arithmetic only.
template <class F>
  requires std::same_as<F, float>
constexpr Guarded<std::int64_t> saturate_to_range(F x, std::int64_t lo, std::int64_t hi) noexcept {
  return detail::round_saturate(x, lo, hi);
}

/// round(x) saturated to the range of integer type I (up to int64; not uint64).
template <std::integral I>
constexpr Guarded<I> saturate_cast(double x) noexcept {
  static_assert(sizeof(I) < 8 || std::is_signed_v<I>, "uint64 limits exceed the int64 core");
  const auto g = saturate_to_range(x, std::numeric_limits<I>::min(), std::numeric_limits<I>::max());
  return {static_cast<I>(g.value), g.intervened};
}
template <std::integral I, class F>
  requires std::same_as<F, float>
constexpr Guarded<I> saturate_cast(F x) noexcept {
  static_assert(sizeof(I) < 8 || std::is_signed_v<I>, "uint64 limits exceed the int64 core");
  const auto g = saturate_to_range(x, std::numeric_limits<I>::min(), std::numeric_limits<I>::max());
  return {static_cast<I>(g.value), g.intervened};
}

/// Limits of a two's-complement signed field of Bits bits.
template <unsigned Bits>
inline constexpr std::int64_t kSignedBitsMax = (std::int64_t{1} << (Bits - 1)) - 1;
template <unsigned Bits>
inline constexpr std::int64_t kSignedBitsMin = -(std::int64_t{1} << (Bits - 1));
/// Upper limit of an unsigned field of Bits bits.
template <unsigned Bits>
inline constexpr std::int64_t kUnsignedBitsMax = (std::int64_t{1} << Bits) - 1;

/// round(x) saturated to a two's-complement signed field of Bits bits (e.g. 14 or 24).
template <unsigned Bits>
constexpr Guarded<std::int32_t> saturate_signed_bits(double x) noexcept {
  static_assert(Bits >= 2 && Bits <= 32);
  const auto g = saturate_to_range(x, kSignedBitsMin<Bits>, kSignedBitsMax<Bits>);
  return {static_cast<std::int32_t>(g.value), g.intervened};
}
template <unsigned Bits, class F>
  requires std::same_as<F, float>
constexpr Guarded<std::int32_t> saturate_signed_bits(F x) noexcept {
  static_assert(Bits >= 2 && Bits <= 32);
  const auto g = saturate_to_range(x, kSignedBitsMin<Bits>, kSignedBitsMax<Bits>);
  return {static_cast<std::int32_t>(g.value), g.intervened};
}

/// round(x) saturated to an unsigned field of Bits bits.
template <unsigned Bits>
constexpr Guarded<std::uint32_t> saturate_unsigned_bits(double x) noexcept {
  static_assert(Bits >= 1 && Bits <= 32);
  const auto g = saturate_to_range(x, 0, kUnsignedBitsMax<Bits>);
  return {static_cast<std::uint32_t>(g.value), g.intervened};
}
template <unsigned Bits, class F>
  requires std::same_as<F, float>
constexpr Guarded<std::uint32_t> saturate_unsigned_bits(F x) noexcept {
  static_assert(Bits >= 1 && Bits <= 32);
  const auto g = saturate_to_range(x, 0, kUnsignedBitsMax<Bits>);
  return {static_cast<std::uint32_t>(g.value), g.intervened};
}

}  // namespace windhover::math
