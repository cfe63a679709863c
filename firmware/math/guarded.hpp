// Guarded scalar operations for the control loop.
//
// Every singularity the controllers can meet (division by a value that may be zero or tiny,
// asin/acos outside [-1, 1], sqrt of a negative, non-finite inputs) goes through one function
// here. Each returns its result and whether it had to intervene, so callers can count
// interventions (see `counted`) instead of silently producing NaN.
//
// safe_div, clamp and rate_limit are constexpr; the ones that need libm (asin, acos, sqrt,
// fmod) are not, because <cmath> is not constexpr in C++20. Finiteness tests are plain
// comparisons, so they stay correct only without -ffast-math (which the project never uses).
// Each function works in the type of its first argument (the flight code's Real, the codec's
// double); the other arguments convert to it.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "firmware/math/elementary.hpp"

namespace windhover::math {

template <class T>
struct Guarded {
  T value;
  bool intervened;
};

/// g.value; increments `counter` (saturating at its maximum) when g.intervened.
template <class T>
constexpr T counted(const Guarded<T>& g, std::uint32_t& counter) noexcept {
  if (g.intervened && counter < std::numeric_limits<std::uint32_t>::max()) ++counter;
  return g.value;
}

namespace detail {
template <class T>
constexpr bool is_nan(T x) noexcept { return x != x; }
template <class T>
constexpr bool is_finite(T x) noexcept {
  return x >= -std::numeric_limits<T>::max() && x <= std::numeric_limits<T>::max();
}
template <class T>
constexpr T abs(T x) noexcept { return x < T(0) ? -x : x; }
/// The type of a function's first argument, not deduced from the others.
template <class T>
using Same = std::type_identity_t<T>;
}  // namespace detail

/// num / den. When |den| < min_abs_den, an input is not finite, or the quotient would not be
/// finite, returns fallback and intervened = true.
template <class T>
constexpr Guarded<T> safe_div(T num, detail::Same<T> den, detail::Same<T> fallback,
                              detail::Same<T> min_abs_den = T(1e-12)) noexcept {
  if (!detail::is_finite(num) || !detail::is_finite(den) || detail::abs(den) < min_abs_den) {
    return {fallback, true};
  }
  if (den == T(0)) return {fallback, true};  // min_abs_den <= 0 (or NaN) let a zero through
  const T q = num / den;
  if (!detail::is_finite(q)) return {fallback, true};
  return {q, false};
}

/// x clamped to [lo, hi] (lo <= hi). NaN maps to the midpoint of the range (lo if the midpoint
/// is not finite, e.g. for an unbounded side), flagged.
template <class T>
constexpr Guarded<T> clamp(T x, detail::Same<T> lo, detail::Same<T> hi) noexcept {
  if (detail::is_nan(x)) {
    const T mid = T(0.5) * lo + T(0.5) * hi;  // no overflow for finite lo, hi
    if (detail::is_finite(mid)) return {mid, true};
    return {detail::is_finite(lo) ? lo : (detail::is_finite(hi) ? hi : T(0)), true};
  }
  if (x < lo) return {lo, true};
  if (x > hi) return {hi, true};
  return {x, false};
}

/// asin with its argument clamped to [-1, 1] [rad]; NaN gives 0, flagged.
template <class T>
Guarded<T> safe_asin(T x) noexcept {
  if (detail::is_nan(x)) return {T(0), true};
  const Guarded<T> c = clamp(x, T(-1), T(1));
  return {math::asin(c.value), c.intervened};
}

/// acos with its argument clamped to [-1, 1] [rad]; NaN gives pi/2, flagged.
template <class T>
Guarded<T> safe_acos(T x) noexcept {
  if (detail::is_nan(x)) return {math::acos(T(0)), true};
  const Guarded<T> c = clamp(x, T(-1), T(1));
  return {math::acos(c.value), c.intervened};
}

/// sqrt of max(x, 0); a negative or NaN argument gives 0, flagged. -0.0 gives -0.0 and +Inf
/// gives +Inf, not flagged (both are the exact square roots).
template <class T>
Guarded<T> safe_sqrt(T x) noexcept {
  if (!(x >= T(0))) return {T(0), true};
  return {std::sqrt(x), false};
}

/// Angle wrapped to [-pi, pi) [rad]. intervened = the input was outside that range or not
/// finite (non-finite gives 0).
template <class T>
Guarded<T> wrap_pi(T a_rad) noexcept {
  constexpr T kPi = T(3.14159265358979323846);
  if (!detail::is_finite(a_rad)) return {T(0), true};
  if (a_rad >= -kPi && a_rad < kPi) return {a_rad, false};
  T w = std::fmod(a_rad + kPi, T(2) * kPi);
  if (w < T(0)) w += T(2) * kPi;
  w -= kPi;
  if (w >= kPi) w = -kPi;  // fmod rounding at the upper edge
  return {w, true};
}

/// Moves previous towards target by at most max_step (>= 0). intervened = the step was
/// limited, or target was not finite (then previous is held), or previous was not finite (then
/// target is taken). A negative or NaN max_step counts as 0.
template <class T>
constexpr Guarded<T> rate_limit(T target, detail::Same<T> previous,
                                detail::Same<T> max_step) noexcept {
  if (!detail::is_finite(target)) return {previous, true};
  if (!detail::is_finite(previous)) return {target, true};
  const T step = max_step >= T(0) ? max_step : T(0);
  const T d = target - previous;
  if (d > step) return {previous + step, true};
  if (d < -step) return {previous - step, true};
  return {target, false};
}

}  // namespace windhover::math
