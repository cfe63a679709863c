// Guarded scalar operations for the control loop.
//
// Every singularity the controllers can meet (division by a value that may be zero or tiny,
// asin/acos outside [-1, 1], sqrt of a negative, non-finite inputs) goes through one function
// here. Each returns its result and whether it had to intervene, so callers can count
// interventions instead of silently producing NaN.
#pragma once

#include <cmath>

namespace windhover::math {

template <class T>
struct Guarded {
  T value;
  bool intervened;
};

/// num / den. When |den| < min_abs_den or the quotient would not be finite, returns fallback
/// and intervened = true.
inline Guarded<double> safe_div(double num, double den, double fallback,
                                double min_abs_den = 1e-12) noexcept {
  if (!std::isfinite(num) || !std::isfinite(den) || std::fabs(den) < min_abs_den) {
    return {fallback, true};
  }
  const double q = num / den;
  if (!std::isfinite(q)) return {fallback, true};
  return {q, false};
}

/// x clamped to [lo, hi]; NaN maps to the midpoint of the range, flagged.
inline Guarded<double> clamp(double x, double lo, double hi) noexcept {
  if (std::isnan(x)) return {0.5 * (lo + hi), true};
  if (x < lo) return {lo, true};
  if (x > hi) return {hi, true};
  return {x, false};
}

/// asin with its argument clamped to [-1, 1] [rad]; NaN gives 0, flagged.
inline Guarded<double> safe_asin(double x) noexcept {
  if (std::isnan(x)) return {0.0, true};
  const Guarded<double> c = clamp(x, -1.0, 1.0);
  return {std::asin(c.value), c.intervened};
}

/// acos with its argument clamped to [-1, 1] [rad]; NaN gives pi/2, flagged.
inline Guarded<double> safe_acos(double x) noexcept {
  if (std::isnan(x)) return {std::acos(0.0), true};
  const Guarded<double> c = clamp(x, -1.0, 1.0);
  return {std::acos(c.value), c.intervened};
}

/// sqrt of max(x, 0); a negative or NaN argument gives 0, flagged.
inline Guarded<double> safe_sqrt(double x) noexcept {
  if (!(x >= 0.0)) return {0.0, true};
  return {std::sqrt(x), false};
}

/// Angle wrapped to [-pi, pi) [rad]. intervened = the input was outside that range or not
/// finite (non-finite gives 0).
inline Guarded<double> wrap_pi(double a_rad) noexcept {
  constexpr double kPi = 3.14159265358979323846;
  if (!std::isfinite(a_rad)) return {0.0, true};
  if (a_rad >= -kPi && a_rad < kPi) return {a_rad, false};
  double w = std::fmod(a_rad + kPi, 2.0 * kPi);
  if (w < 0.0) w += 2.0 * kPi;
  w -= kPi;
  if (w >= kPi) w = -kPi;  // fmod rounding at the upper edge
  return {w, true};
}

/// Moves previous towards target by at most max_step (>= 0). intervened = the step was limited
/// or target was not finite (then previous is held).
inline Guarded<double> rate_limit(double target, double previous, double max_step) noexcept {
  if (!std::isfinite(target)) return {previous, true};
  const double d = target - previous;
  if (d > max_step) return {previous + max_step, true};
  if (d < -max_step) return {previous - max_step, true};
  return {target, false};
}

}  // namespace windhover::math
