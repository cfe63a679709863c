// The firmware's own elementary functions: the same bits on every target.
//
// The C libraries of the host (glibc) and of the image (newlib) differ by one ulp in tanh, sin,
// cos and asin for a few percent of arguments, and one ulp in a network's hidden unit grows into
// different rotor commands within seconds (docs/floating-point.md). These are computed with
// IEEE double +, -, *, /, comparisons, bit manipulation and sqrt (correctly rounded by IEEE 754,
// an FPU instruction on both targets) only, in elementary.cpp, which is compiled with the
// project's floating-point contract (no contraction into FMA, no excess precision, round to
// nearest): any conforming target computes the same result for the same argument.
//
// Accuracy against a high-precision reference (tests/firmware/math, docs/floating-point.md):
// double versions at most 1 ulp (tanh: 2.1 ulp, measured 2.08); the float versions are the double ones
// rounded once to float, at most 1 ulp. Policy at the edges: NaN in gives NaN out; +-0 keeps
// its sign where the function is odd; exp overflows to +inf and underflows through the
// subnormals to +0; sin and cos of +-inf are NaN; asin and acos outside [-1, 1] are NaN (the
// flight code clamps first: guarded.hpp). sin and cos reduce the argument with a three-part
// pi/2 (Cody-Waite): accurate for |x| < 2^20 pi/2 (about 1.6e6 rad); beyond that the result
// is still the same on every target but its error is not bounded, and from 2^51 on it is NaN.
#pragma once

namespace windhover::math {

[[nodiscard]] double exp(double x) noexcept;
[[nodiscard]] double expm1(double x) noexcept;
[[nodiscard]] double tanh(double x) noexcept;
[[nodiscard]] double sin(double x_rad) noexcept;
[[nodiscard]] double cos(double x_rad) noexcept;
[[nodiscard]] double asin(double x) noexcept;  ///< [rad]
[[nodiscard]] double acos(double x) noexcept;  ///< [rad]
/// x^(1/n) for x >= 0 and n >= 1 (NaN otherwise): the Nguyen-Widrow scale of the networks.
[[nodiscard]] double root(double x, int n) noexcept;

[[nodiscard]] float exp(float x) noexcept;
[[nodiscard]] float expm1(float x) noexcept;
[[nodiscard]] float tanh(float x) noexcept;
[[nodiscard]] float sin(float x_rad) noexcept;
[[nodiscard]] float cos(float x_rad) noexcept;
[[nodiscard]] float asin(float x) noexcept;
[[nodiscard]] float acos(float x) noexcept;

}  // namespace windhover::math
