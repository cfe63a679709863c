// Saturating conversions from floating point to integers, free of undefined behaviour.
//
// Converting an out-of-range or non-finite double to an integer is undefined behaviour in C++;
// these functions never do it. Rounding: to nearest, ties away from zero. Out-of-range values
// saturate to the nearest limit; NaN maps to 0; +Inf / -Inf to the upper / lower limit. Every
// one of those cases sets `intervened`.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>

#include "firmware/math/guarded.hpp"

namespace windhover::math {

/// round(x) saturated to [lo, hi]; lo <= hi, both exactly representable as double.
inline Guarded<std::int64_t> saturate_to_range(double x, std::int64_t lo,
                                               std::int64_t hi) noexcept {
  if (std::isnan(x)) return {0 < lo ? lo : (0 > hi ? hi : 0), true};
  const double r = std::round(x);
  if (r < static_cast<double>(lo)) return {lo, true};
  if (r > static_cast<double>(hi)) return {hi, true};
  return {static_cast<std::int64_t>(r), false};
}

/// round(x) saturated to the range of integer type I.
template <std::integral I>
inline Guarded<I> saturate_cast(double x) noexcept {
  static_assert(sizeof(I) <= 4, "64-bit limits are not exactly representable as double");
  const auto g = saturate_to_range(x, std::numeric_limits<I>::min(), std::numeric_limits<I>::max());
  return {static_cast<I>(g.value), g.intervened};
}

/// round(x) saturated to a two's-complement signed field of Bits bits (e.g. 14 or 24).
template <unsigned Bits>
inline Guarded<std::int32_t> saturate_signed_bits(double x) noexcept {
  static_assert(Bits >= 2 && Bits <= 32);
  constexpr std::int64_t hi = (std::int64_t{1} << (Bits - 1)) - 1;
  constexpr std::int64_t lo = -(std::int64_t{1} << (Bits - 1));
  const auto g = saturate_to_range(x, lo, hi);
  return {static_cast<std::int32_t>(g.value), g.intervened};
}

/// round(x) saturated to an unsigned field of Bits bits.
template <unsigned Bits>
inline Guarded<std::uint32_t> saturate_unsigned_bits(double x) noexcept {
  static_assert(Bits >= 1 && Bits <= 32);
  constexpr std::int64_t hi = (std::int64_t{1} << Bits) - 1;
  const auto g = saturate_to_range(x, 0, hi);
  return {static_cast<std::uint32_t>(g.value), g.intervened};
}

}  // namespace windhover::math
