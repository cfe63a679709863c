// The firmware's elementary functions (elementary.hpp). The algorithms are those of Sun's
// fdlibm 5.3 (exp, expm1, tanh, the sin/cos kernels with the medium Cody-Waite reduction, asin,
// acos), whose polynomial coefficients are kept; the code is rewritten around std::bit_cast and
// written so that every operation is one IEEE operation in source order: with
// -ffp-contract=off (windhover_firmware_flags) nothing fuses or reorders.
//
// fdlibm's notice: Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
// Developed at SunSoft, a Sun Microsystems, Inc. business. Permission to use, copy, modify, and
// distribute this software is freely granted, provided that this notice is preserved.
#include "firmware/math/elementary.hpp"

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>

// The contract: no excess precision (every double operation rounds to double, every float one
// to float), IEEE 754 binary64 and binary32.
static_assert(FLT_EVAL_METHOD == 0, "the floating-point contract needs FLT_EVAL_METHOD == 0");
static_assert(std::numeric_limits<double>::is_iec559 && std::numeric_limits<float>::is_iec559);

namespace windhover::math {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::uint32_t high_word(double x) noexcept {
  return static_cast<std::uint32_t>(std::bit_cast<std::uint64_t>(x) >> 32);
}
/// x with its low 32 bits cleared.
double clear_low_word(double x) noexcept {
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) & 0xFFFFFFFF00000000ULL);
}
/// 2^k for -1022 <= k <= 1023, exactly.
double two_to(int k) noexcept {
  return std::bit_cast<double>(static_cast<std::uint64_t>(k + 1023) << 52);
}
/// x * 2^k for any k that keeps the result in range or lets it overflow/underflow once.
double scale(double x, int k) noexcept {
  if (k > 1023) {
    x *= 0x1p1023;
    k -= 1023;
    if (k > 1023) k = 1023;
  } else if (k < -1022) {
    x *= 0x1p-969;  // -1022 + 53: stay normal until the last multiplication
    k += 969;
    if (k < -1022) k = -1022;
  }
  return x * two_to(k);
}
/// round(x) to the nearest integer (ties to even) for |x| < 2^51, as a double.
double round_nearest(double x) noexcept {
  constexpr double kShift = 0x1.8p52;
  return (x + kShift) - kShift;
}
bool is_nan(double x) noexcept { return x != x; }

constexpr double kLn2Hi = 0x1.62e42fee00000p-1;
constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;
constexpr double kInvLn2 = 0x1.71547652b82fep+0;

}  // namespace

double exp(double x) noexcept {
  constexpr double kOverflow = 0x1.62e42fefa39efp+9;    // 709.78...: largest x with a finite result
  constexpr double kUnderflow = -0x1.74910d52d3051p+9;  // -745.13...: below, exp(x) rounds to 0
  constexpr double P1 = 1.66666666666666019037e-01;
  constexpr double P2 = -2.77777777770155933842e-03;
  constexpr double P3 = 6.61375632143793436117e-05;
  constexpr double P4 = -1.65339022054652515390e-06;
  constexpr double P5 = 4.13813679705723846039e-08;
  if (is_nan(x)) return x;
  if (x > kOverflow) return kInf;
  if (x < kUnderflow) return 0.0;
  const double ax = std::fabs(x);
  double hi = 0.0;
  double lo = 0.0;
  int k = 0;
  if (ax > 0.5 * kLn2Hi) {  // reduce: x = k ln2 + r, |r| <= 0.5 ln2
    const double fk = round_nearest(kInvLn2 * x);
    k = static_cast<int>(fk);
    hi = x - fk * kLn2Hi;  // exact: kLn2Hi has 32 significant bits, |k| < 2^11
    lo = fk * kLn2Lo;
    x = hi - lo;
  } else if (ax < 0x1p-28) {
    return 1.0 + x;
  }
  // exp(r) = 1 + r + r c / (2 - c), c = r - r^2 (P1 + ... + P5 r^8) (Remez on [0, 0.347])
  const double t = x * x;
  const double c = x - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
  if (k == 0) return 1.0 - ((x * c) / (c - 2.0) - x);
  const double y = 1.0 - ((lo - (x * c) / (2.0 - c)) - hi);
  return scale(y, k);
}

double expm1(double x) noexcept {
  constexpr double Q1 = -3.33333333333331316428e-02;
  constexpr double Q2 = 1.58730158725481460165e-03;
  constexpr double Q3 = -7.93650757867487942473e-05;
  constexpr double Q4 = 4.00821782732936239552e-06;
  constexpr double Q5 = -2.01099218183624371326e-07;
  if (is_nan(x)) return x;
  const bool negative = x < 0.0;
  const double ax = std::fabs(x);
  if (ax >= 56.0 * kLn2Hi) {  // exp(x) dwarfs 1 (or vanishes against it)
    if (negative) return -1.0;
    return exp(x) - 1.0;  // 1 is below half an ulp of exp(x): this is exp(x) rounded
  }
  double c = 0.0;
  int k = 0;
  if (ax > 0.5 * kLn2Hi) {
    const double fk = round_nearest(kInvLn2 * x);
    k = static_cast<int>(fk);
    const double hi = x - fk * kLn2Hi;
    const double lo = fk * kLn2Lo;
    x = hi - lo;
    c = (hi - x) - lo;  // the rounding error of the reduction
  } else if (ax < 0x1p-54) {
    return x;
  }
  // x now in [-0.5 ln2, 0.5 ln2]: expm1(x) = x + x^2/2 + x^3/2 (3 - r1 x/2)... (fdlibm)
  const double hfx = 0.5 * x;
  const double hxs = x * hfx;
  const double r1 = 1.0 + hxs * (Q1 + hxs * (Q2 + hxs * (Q3 + hxs * (Q4 + hxs * Q5))));
  const double t = 3.0 - r1 * hfx;
  double e = hxs * ((r1 - t) / (6.0 - x * t));
  if (k == 0) return x - (x * e - hxs);
  e = x * (e - c) - c;
  e -= hxs;
  if (k == -1) return 0.5 * (x - e) - 0.5;
  if (k == 1) {
    if (x < -0.25) return -2.0 * (e - (x + 0.5));
    return 1.0 + 2.0 * (x - e);
  }
  if (k <= -2 || k > 56) {
    const double y = 1.0 - (e - x);
    return scale(y, k) - 1.0;
  }
  if (k < 20) {
    const double t1 = 1.0 - two_to(-k);  // exact
    const double y = t1 - (e - x);
    return y * two_to(k);
  }
  const double t2 = two_to(-k);
  double y = x - (e + t2);
  y += 1.0;
  return y * two_to(k);
}

double tanh(double x) noexcept {
  if (is_nan(x)) return x;
  const double ax = std::fabs(x);
  double z;
  if (ax < 0x1p-55) {
    return x;  // tanh(x) = x - x^3/3: x is the rounded result (and keeps the sign of +-0)
  } else if (ax < 1.0) {
    const double t = expm1(-2.0 * ax);
    z = -t / (t + 2.0);
  } else if (ax < 22.0) {
    const double t = expm1(2.0 * ax);
    z = 1.0 - 2.0 / (t + 2.0);
  } else {
    z = 1.0;  // 1 - tanh(22) < 2^-63: 1 is the rounded result
  }
  return x < 0.0 ? -z : z;
}

namespace {

// sin(x + y) and cos(x + y) on [-pi/4, pi/4], y the tail of the reduced argument (fdlibm's
// __kernel_sin and __kernel_cos).
double kernel_sin(double x, double y, bool tail) noexcept {
  constexpr double S1 = -1.66666666666666324348e-01;
  constexpr double S2 = 8.33333333332248946124e-03;
  constexpr double S3 = -1.98412698298579493134e-04;
  constexpr double S4 = 2.75573137070700676789e-06;
  constexpr double S5 = -2.50507602534068634195e-08;
  constexpr double S6 = 1.58969099521155010221e-10;
  if (std::fabs(x) < 0x1p-27) return x;
  const double z = x * x;
  const double v = z * x;
  const double r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  if (!tail) return x + v * (S1 + z * r);
  return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}

double kernel_cos(double x, double y) noexcept {
  constexpr double C1 = 4.16666666666666019037e-02;
  constexpr double C2 = -1.38888888888741095749e-03;
  constexpr double C3 = 2.48015872894767294178e-05;
  constexpr double C4 = -2.75573143513906633035e-07;
  constexpr double C5 = 2.08757232129817482790e-09;
  constexpr double C6 = -1.13596475577881948265e-11;
  const double ax = std::fabs(x);
  if (ax < 0x1p-27) return 1.0;
  const double z = x * x;
  const double r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
  if (ax < 0.3) return 1.0 - (0.5 * z - (z * r - x * y));
  // 1 - z/2 = (1 - qx) - (z/2 - qx) with qx exact, so that the first difference is exact.
  const double qx = ax > 0.78125 ? 0.28125 : clear_low_word(std::bit_cast<double>(
                                                 std::bit_cast<std::uint64_t>(ax) - (0x00200000ULL << 32)));
  const double hz = 0.5 * z - qx;
  const double a = 1.0 - qx;
  return a - (hz - (z * r - x * y));
}

struct Reduced {
  double hi;  ///< x - n pi/2, |hi| <= about pi/4
  double lo;  ///< its tail
  int quadrant;  ///< n mod 4
};

/// x = n pi/2 + (hi + lo) with pi/2 in three 33-bit parts (fdlibm's medium case): exact
/// products for |n| < 2^20, about 118 bits of pi/2 in all.
Reduced reduce_pio2(double x) noexcept {
  constexpr double kInvPio2 = 0x1.45f306dc9c883p-1;
  constexpr double kPio2_1 = 0x1.921fb54400000p+0;
  constexpr double kPio2_1t = 0x1.0b4611a626331p-34;
  constexpr double kPio2_2 = 0x1.0b4611a600000p-34;
  constexpr double kPio2_2t = 0x1.3198a2e037073p-69;
  constexpr double kPio2_3 = 0x1.3198a2e000000p-69;
  constexpr double kPio2_3t = 0x1.b839a252049c1p-104;
  const double fn = round_nearest(x * kInvPio2);
  const auto exponent = [](double v) { return static_cast<int>((high_word(v) >> 20) & 0x7FF); };
  const int ex = exponent(x);
  double r = x - fn * kPio2_1;
  double w = fn * kPio2_1t;
  double y0 = r - w;
  if (ex - exponent(y0) > 16) {  // cancellation: take the next 33 bits
    double t = r;
    w = fn * kPio2_2;
    r = t - w;
    w = fn * kPio2_2t - ((t - r) - w);
    y0 = r - w;
    if (ex - exponent(y0) > 49) {
      t = r;
      w = fn * kPio2_3;
      r = t - w;
      w = fn * kPio2_3t - ((t - r) - w);
      y0 = r - w;
    }
  }
  const double y1 = (r - y0) - w;
  // fn is an integer below 2^52 in magnitude: its low two bits are the quadrant.
  const auto n = static_cast<std::int64_t>(fn);
  return {y0, y1, static_cast<int>(static_cast<std::uint64_t>(n) & 3U)};
}

}  // namespace

double sin(double x_rad) noexcept {
  const double ax = std::fabs(x_rad);
  if (ax <= 0x1.921fb54442d18p-1) return kernel_sin(x_rad, 0.0, false);  // |x| <= pi/4
  if (!(ax <= std::numeric_limits<double>::max())) return kNaN;            // inf, NaN
  if (ax >= 0x1p51) return kNaN;  // beyond the reduction's integer range
  const Reduced r = reduce_pio2(x_rad);
  switch (r.quadrant) {
    case 0: return kernel_sin(r.hi, r.lo, true);
    case 1: return kernel_cos(r.hi, r.lo);
    case 2: return -kernel_sin(r.hi, r.lo, true);
    default: return -kernel_cos(r.hi, r.lo);
  }
}

double cos(double x_rad) noexcept {
  const double ax = std::fabs(x_rad);
  if (ax <= 0x1.921fb54442d18p-1) return kernel_cos(x_rad, 0.0);
  if (!(ax <= std::numeric_limits<double>::max())) return kNaN;
  if (ax >= 0x1p51) return kNaN;
  const Reduced r = reduce_pio2(x_rad);
  switch (r.quadrant) {
    case 0: return kernel_cos(r.hi, r.lo);
    case 1: return -kernel_sin(r.hi, r.lo, true);
    case 2: return -kernel_cos(r.hi, r.lo);
    default: return kernel_sin(r.hi, r.lo, true);
  }
}

namespace {

constexpr double kPio2Hi = 0x1.921fb54442d18p+0;
constexpr double kPio2Lo = 0x1.1a62633145c07p-54;
constexpr double kPio4Hi = 0x1.921fb54442d18p-1;
constexpr double kPi = 0x1.921fb54442d18p+1;

/// (asin(sqrt t) - sqrt t) / (sqrt t)^3 ... fdlibm's rational R(t) = p(t) / q(t) for asin/acos.
double asin_r(double t) noexcept {
  constexpr double pS0 = 1.66666666666666657415e-01;
  constexpr double pS1 = -3.25565818622400915405e-01;
  constexpr double pS2 = 2.01212532134862925881e-01;
  constexpr double pS3 = -4.00555345006794114027e-02;
  constexpr double pS4 = 7.91534994289814532176e-04;
  constexpr double pS5 = 3.47933107596021167570e-05;
  constexpr double qS1 = -2.40339491173441421878e+00;
  constexpr double qS2 = 2.02094576023350569471e+00;
  constexpr double qS3 = -6.88283971605453293030e-01;
  constexpr double qS4 = 7.70381505559019352791e-02;
  const double p = t * (pS0 + t * (pS1 + t * (pS2 + t * (pS3 + t * (pS4 + t * pS5)))));
  const double q = 1.0 + t * (qS1 + t * (qS2 + t * (qS3 + t * qS4)));
  return p / q;
}

}  // namespace

double asin(double x) noexcept {
  const double ax = std::fabs(x);
  if (!(ax <= 1.0)) return kNaN;  // |x| > 1, NaN
  if (ax == 1.0) return x * kPio2Hi + x * kPio2Lo;
  if (ax < 0.5) {
    if (ax < 0x1p-27) return x;
    const double t = x * x;
    return x + x * asin_r(t);
  }
  // asin(x) = pi/2 - 2 asin(sqrt((1 - x)/2))
  const double w = 1.0 - ax;
  const double t = w * 0.5;
  const double r = asin_r(t);
  const double s = std::sqrt(t);
  double result;
  if (ax >= 0.975) {
    result = kPio2Hi - (2.0 * (s + s * r) - kPio2Lo);
  } else {
    const double sh = clear_low_word(s);
    const double c = (t - sh * sh) / (s + sh);  // s = sh + c, c the tail
    const double p = 2.0 * s * r - (kPio2Lo - 2.0 * c);
    const double q = kPio4Hi - 2.0 * sh;
    result = kPio4Hi - (p - q);
  }
  return x < 0.0 ? -result : result;
}

double acos(double x) noexcept {
  const double ax = std::fabs(x);
  if (!(ax <= 1.0)) return kNaN;
  if (ax == 1.0) return x > 0.0 ? 0.0 : kPi + 2.0 * kPio2Lo;
  if (ax < 0.5) {
    if (ax <= 0x1p-57) return kPio2Hi + kPio2Lo;
    const double z = x * x;
    const double r = asin_r(z);
    return kPio2Hi - (x - (kPio2Lo - x * r));
  }
  if (x < 0.0) {  // acos(x) = pi - 2 asin(sqrt((1 + x)/2))
    const double z = (1.0 + x) * 0.5;
    const double r = asin_r(z);
    const double s = std::sqrt(z);
    const double w = r * s - kPio2Lo;
    return kPi - 2.0 * (s + w);
  }
  // acos(x) = 2 asin(sqrt((1 - x)/2))
  const double z = (1.0 - x) * 0.5;
  const double s = std::sqrt(z);
  const double df = clear_low_word(s);
  const double c = (z - df * df) / (s + df);
  const double r = asin_r(z);
  const double w = r * s + c;
  return 2.0 * (df + w);
}

double root(double x, int n) noexcept {
  if (is_nan(x) || x < 0.0 || n < 1) return kNaN;
  if (n == 1 || x == 0.0 || x == kInf) return x;
  // Start above the root (a power of two at least x^(1/n)); Newton's steps on y^n = x then fall
  // monotonically until rounding stops them.
  const int ex = static_cast<int>((high_word(x) >> 20) & 0x7FF) - 1023;  // subnormals: -1023
  const int e0 = ex >= 0 ? (ex + 1 + n - 1) / n : -((-ex - 1) / n);
  double y = two_to(e0 < 1023 ? e0 : 1023);
  for (int i = 0; i < 2000; ++i) {
    double p = 1.0;
    for (int j = 1; j < n; ++j) p *= y;
    const double next = y - (y - x / p) / static_cast<double>(n);
    if (!(next < y)) break;
    y = next;
  }
  return y;
}

// Float: the double function rounded once. Its error below 2 ulp of double is 2^-28 ulp of
// float, so the float result is the correctly rounded one except within 2^-28 ulp of a halfway
// case: at most 0.5 + 2^-28 ulp.
float exp(float x) noexcept { return static_cast<float>(exp(static_cast<double>(x))); }
float expm1(float x) noexcept { return static_cast<float>(expm1(static_cast<double>(x))); }
float tanh(float x) noexcept { return static_cast<float>(tanh(static_cast<double>(x))); }
float sin(float x_rad) noexcept { return static_cast<float>(sin(static_cast<double>(x_rad))); }
float cos(float x_rad) noexcept { return static_cast<float>(cos(static_cast<double>(x_rad))); }
float asin(float x) noexcept { return static_cast<float>(asin(static_cast<double>(x))); }
float acos(float x) noexcept { return static_cast<float>(acos(static_cast<double>(x))); }

}  // namespace windhover::math
