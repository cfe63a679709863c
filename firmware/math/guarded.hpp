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
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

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
constexpr bool is_nan(double x) noexcept { return x != x; }
constexpr bool is_finite(double x) noexcept {
  return x >= -std::numeric_limits<double>::max() && x <= std::numeric_limits<double>::max();
}
constexpr double abs(double x) noexcept { return x < 0.0 ? -x : x; }
}  // namespace detail

/// num / den. When |den| < min_abs_den, an input is not finite, or the quotient would not be
/// finite, returns fallback and intervened = true.
constexpr Guarded<double> safe_div(double num, double den, double fallback,
                                   double min_abs_den = 1e-12) noexcept {
  if (!detail::is_finite(num) || !detail::is_finite(den) || detail::abs(den) < min_abs_den) {
    return {fallback, true};
  }
  if (den == 0.0) return {fallback, true};  // min_abs_den <= 0 (or NaN) let a zero through
  const double q = num / den;
  if (!detail::is_finite(q)) return {fallback, true};
  return {q, false};
}

/// x clamped to [lo, hi] (lo <= hi). NaN maps to the midpoint of the range (lo if the midpoint
/// is not finite, e.g. for an unbounded side), flagged.
constexpr Guarded<double> clamp(double x, double lo, double hi) noexcept {
  if (detail::is_nan(x)) {
    const double mid = 0.5 * lo + 0.5 * hi;  // no overflow for finite lo, hi
    if (detail::is_finite(mid)) return {mid, true};
    return {detail::is_finite(lo) ? lo : (detail::is_finite(hi) ? hi : 0.0), true};
  }
  if (x < lo) return {lo, true};
  if (x > hi) return {hi, true};
  return {x, false};
}

/// asin with its argument clamped to [-1, 1] [rad]; NaN gives 0, flagged.
inline Guarded<double> safe_asin(double x) noexcept {
  if (detail::is_nan(x)) return {0.0, true};
  const Guarded<double> c = clamp(x, -1.0, 1.0);
  return {std::asin(c.value), c.intervened};
}

/// acos with its argument clamped to [-1, 1] [rad]; NaN gives pi/2, flagged.
inline Guarded<double> safe_acos(double x) noexcept {
  if (detail::is_nan(x)) return {std::acos(0.0), true};
  const Guarded<double> c = clamp(x, -1.0, 1.0);
  return {std::acos(c.value), c.intervened};
}

/// sqrt of max(x, 0); a negative or NaN argument gives 0, flagged. -0.0 gives -0.0 and +Inf
/// gives +Inf, not flagged (both are the exact square roots).
inline Guarded<double> safe_sqrt(double x) noexcept {
  if (!(x >= 0.0)) return {0.0, true};
  return {std::sqrt(x), false};
}

/// Angle wrapped to [-pi, pi) [rad]. intervened = the input was outside that range or not
/// finite (non-finite gives 0).
inline Guarded<double> wrap_pi(double a_rad) noexcept {
  constexpr double kPi = 3.14159265358979323846;
  if (!detail::is_finite(a_rad)) return {0.0, true};
  if (a_rad >= -kPi && a_rad < kPi) return {a_rad, false};
  double w = std::fmod(a_rad + kPi, 2.0 * kPi);
  if (w < 0.0) w += 2.0 * kPi;
  w -= kPi;
  if (w >= kPi) w = -kPi;  // fmod rounding at the upper edge
  return {w, true};
}

/// Moves previous towards target by at most max_step (>= 0). intervened = the step was
/// limited, or target was not finite (then previous is held), or previous was not finite (then
/// target is taken). A negative or NaN max_step counts as 0.
constexpr Guarded<double> rate_limit(double target, double previous, double max_step) noexcept {
  if (!detail::is_finite(target)) return {previous, true};
  if (!detail::is_finite(previous)) return {target, true};
  const double step = max_step >= 0.0 ? max_step : 0.0;
  const double d = target - previous;
  if (d > step) return {previous + step, true};
  if (d < -step) return {previous - step, true};
  return {target, false};
}

}  // namespace windhover::math
