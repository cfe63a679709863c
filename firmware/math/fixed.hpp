// Q-format fixed-point numbers with saturating arithmetic, free of undefined behaviour.
//
// Fixed<IntBits, FracBits> stores value * 2^FracBits in a two's-complement integer of
// IntBits + FracBits bits (8, 16 or 32). IntBits counts the sign bit, so
//   q15    = Fixed<1, 15>  (int16,  [-1, 1 - 2^-15])
//   q31    = Fixed<1, 31>  (int32,  [-1, 1 - 2^-31])
//   q16_16 = Fixed<16, 16> (int32,  [-32768, 32768 - 2^-16])
//
// Every operation is computed exactly in an integer twice as wide as the storage, then
// rounded (mul, div, conversions) and saturated to [min(), max()]. Nothing ever overflows,
// wraps, or right-shifts a negative number. The Guarded<Fixed> forms report `intervened` when
// the exact result had to be saturated (or was undefined: division by zero, NaN input); the
// operators return the same value and drop the flag.
//
// Rounding (one rule everywhere, documented in kRounding): to nearest, ties away from zero.
// It is symmetric, so mul(-a, b) == -mul(a, b) whenever neither saturates.
//
// docs/fixed-point.md holds the table of each alias's range and resolution; it is printed by
// tools/qformat from the constants below, and a CTest check keeps the two equal.
#pragma once

#include <compare>
#include <concepts>
#include <cstdint>
#include <limits>
#include <string_view>
#include <type_traits>

#include "firmware/math/guarded.hpp"
#include "firmware/math/saturate.hpp"

namespace windhover::math {

namespace fixed_policy {
// Human-readable statements of the behaviour implemented below. The qformat tool prints them;
// tests/firmware/math/test_fixed.cpp checks each one against the code.
inline constexpr std::string_view kRounding = "to nearest, ties away from zero";
inline constexpr std::string_view kSaturation =
    "exact result clamped to [min, max]; flagged";
inline constexpr std::string_view kDivByZero =
    "x/0 gives max for x > 0, min for x < 0, 0 for 0/0; flagged";
inline constexpr std::string_view kNegation = "-min saturates to max; flagged";
inline constexpr std::string_view kFromFloat =
    "x * 2^F rounded to nearest, ties away from zero, then saturated; NaN gives 0, "
    "+Inf max, -Inf min; flagged when saturated or NaN";
inline constexpr std::string_view kFromFixed =
    "dropped fraction bits rounded to nearest, ties away from zero, then saturated; "
    "equals from_double(x.to_double())";
inline constexpr std::string_view kToDouble = "exact";
inline constexpr std::string_view kToFloat =
    "exact when the storage has at most 24 significant bits, else to nearest, ties to even";
}  // namespace fixed_policy

namespace detail {

template <unsigned TotalBits>
struct FixedStorage;
template <>
struct FixedStorage<8> {
  using type = std::int8_t;
  using wide = std::int32_t;
};
template <>
struct FixedStorage<16> {
  using type = std::int16_t;
  using wide = std::int32_t;
};
template <>
struct FixedStorage<32> {
  using type = std::int32_t;
  using wide = std::int64_t;
};

}  // namespace detail

template <int IntBits, int FracBits>
class Fixed {
  static_assert(IntBits >= 1, "IntBits counts the sign bit, so it is at least 1");
  static_assert(FracBits >= 0);
  static_assert(IntBits + FracBits == 8 || IntBits + FracBits == 16 || IntBits + FracBits == 32,
                "storage is a full int8, int16 or int32");

 public:
  using storage_type =
      typename detail::FixedStorage<static_cast<unsigned>(IntBits + FracBits)>::type;
  /// Holds any exact intermediate: sums, products of two raws, a raw shifted by FracBits.
  using wide_type = typename detail::FixedStorage<static_cast<unsigned>(IntBits + FracBits)>::wide;

  static constexpr int kIntBits = IntBits;    ///< including the sign bit
  static constexpr int kFracBits = FracBits;  ///< value = raw * 2^-FracBits
  static constexpr int kTotalBits = IntBits + FracBits;
  static constexpr storage_type kRawMin = std::numeric_limits<storage_type>::min();
  static constexpr storage_type kRawMax = std::numeric_limits<storage_type>::max();
  /// 2^FracBits, exact.
  static constexpr wide_type kOne = wide_type{1} << FracBits;
  /// Spacing between neighbouring values, 2^-FracBits (exact in double).
  static constexpr double kResolution = 1.0 / static_cast<double>(kOne);
  /// Smallest and largest representable values (exact in double).
  static constexpr double kMinValue = static_cast<double>(kRawMin) * kResolution;
  static constexpr double kMaxValue = static_cast<double>(kRawMax) * kResolution;

  static_assert(2 * kTotalBits <= std::numeric_limits<wide_type>::digits + 1,
                "wide_type must hold the product of two raws");

  constexpr Fixed() noexcept = default;

  /// Saturating conversion from float or double; see from_double / from_float.
  template <std::floating_point F>
  explicit constexpr Fixed(F x) noexcept : raw_{from_floating(x).value.raw_} {}

  [[nodiscard]] static constexpr Fixed from_raw(storage_type raw) noexcept {
    Fixed f;
    f.raw_ = raw;
    return f;
  }
  [[nodiscard]] static constexpr Fixed min() noexcept { return from_raw(kRawMin); }
  [[nodiscard]] static constexpr Fixed max() noexcept { return from_raw(kRawMax); }
  /// The smallest positive value, one unit in the last place.
  [[nodiscard]] static constexpr Fixed epsilon() noexcept { return from_raw(1); }

  [[nodiscard]] constexpr storage_type raw() const noexcept { return raw_; }

  // ---- conversions -----------------------------------------------------------------------

  /// round(x * 2^F) saturated (fixed_policy::kFromFloat). Exact scaling, one rounding.
  [[nodiscard]] static constexpr Guarded<Fixed> from_double(double x) noexcept {
    return from_floating(x);
  }
  /// Same rule as from_double, computed in float only (no double arithmetic).
  [[nodiscard]] static constexpr Guarded<Fixed> from_float(float x) noexcept {
    return from_floating(x);
  }
  /// Exact: every raw value fits in a double's 53-bit significand.
  [[nodiscard]] constexpr double to_double() const noexcept {
    return static_cast<double>(raw_) * kResolution;
  }
  /// One rounding (int to float, to nearest even), then an exact power-of-two scaling.
  [[nodiscard]] constexpr float to_float() const noexcept {
    return static_cast<float>(raw_) * static_cast<float>(kResolution);
  }

  /// Another Q format converted to this one: rounded to nearest, ties away from zero (when
  /// bits of fraction are dropped), then saturated. Equal to from_double(x.to_double()).
  template <int OtherInt, int OtherFrac>
  [[nodiscard]] static constexpr Guarded<Fixed> from(Fixed<OtherInt, OtherFrac> x) noexcept {
    // |raw| <= 2^31 and a shift of at most 31 fit in int64.
    const std::int64_t raw = x.raw();
    if constexpr (FracBits >= OtherFrac) {
      return saturate64(raw * (std::int64_t{1} << (FracBits - OtherFrac)));
    } else {
      constexpr int kDrop = OtherFrac - FracBits;
      constexpr std::int64_t half = std::int64_t{1} << (kDrop - 1);
      return saturate64(raw >= 0 ? (raw + half) >> kDrop : -((-raw + half) >> kDrop));
    }
  }

  // ---- arithmetic reporting saturation ---------------------------------------------------

  [[nodiscard]] static constexpr Guarded<Fixed> add(Fixed a, Fixed b) noexcept {
    return saturate(wide_type{a.raw_} + wide_type{b.raw_});
  }
  [[nodiscard]] static constexpr Guarded<Fixed> sub(Fixed a, Fixed b) noexcept {
    return saturate(wide_type{a.raw_} - wide_type{b.raw_});
  }
  /// a * b rounded to nearest, ties away from zero, then saturated.
  /// min() * min() is the only product of a Q0.n format that saturates (to max()).
  [[nodiscard]] static constexpr Guarded<Fixed> mul(Fixed a, Fixed b) noexcept {
    return saturate(round_div_pow2(wide_type{a.raw_} * wide_type{b.raw_}));
  }
  /// a / b rounded to nearest, ties away from zero, then saturated. Division by zero gives
  /// max() / min() / 0 by the sign of a (fixed_policy::kDivByZero), flagged.
  [[nodiscard]] static constexpr Guarded<Fixed> div(Fixed a, Fixed b) noexcept {
    if (b.raw_ == 0) {
      if (a.raw_ > 0) return {max(), true};
      if (a.raw_ < 0) return {min(), true};
      return {Fixed{}, true};
    }
    // Multiplication, not a left shift, so a negative numerator is never shifted.
    const wide_type n = wide_type{a.raw_} * kOne;
    const wide_type d = wide_type{b.raw_};
    const wide_type n_abs = n < 0 ? -n : n;
    const wide_type d_abs = d < 0 ? -d : d;
    wide_type q = n_abs / d_abs;
    if (2 * (n_abs % d_abs) >= d_abs) ++q;
    return saturate((n < 0) != (d < 0) ? -q : q);
  }
  /// -a; -min() saturates to max(), flagged.
  [[nodiscard]] static constexpr Guarded<Fixed> neg(Fixed a) noexcept {
    return saturate(-wide_type{a.raw_});
  }
  /// |a|; |min()| saturates to max(), flagged.
  [[nodiscard]] static constexpr Guarded<Fixed> abs(Fixed a) noexcept {
    return saturate(a.raw_ < 0 ? -wide_type{a.raw_} : wide_type{a.raw_});
  }

  // ---- operators: same values, flag dropped ----------------------------------------------

  friend constexpr Fixed operator+(Fixed a, Fixed b) noexcept { return add(a, b).value; }
  friend constexpr Fixed operator-(Fixed a, Fixed b) noexcept { return sub(a, b).value; }
  friend constexpr Fixed operator*(Fixed a, Fixed b) noexcept { return mul(a, b).value; }
  friend constexpr Fixed operator/(Fixed a, Fixed b) noexcept { return div(a, b).value; }
  constexpr Fixed operator-() const noexcept { return neg(*this).value; }
  constexpr Fixed operator+() const noexcept { return *this; }
  constexpr Fixed& operator+=(Fixed b) noexcept { return *this = *this + b; }
  constexpr Fixed& operator-=(Fixed b) noexcept { return *this = *this - b; }
  constexpr Fixed& operator*=(Fixed b) noexcept { return *this = *this * b; }
  constexpr Fixed& operator/=(Fixed b) noexcept { return *this = *this / b; }

  friend constexpr bool operator==(Fixed a, Fixed b) noexcept = default;
  friend constexpr std::strong_ordering operator<=>(Fixed a, Fixed b) noexcept = default;

 private:
  /// v / 2^FracBits rounded to nearest, ties away from zero. Shifts only non-negative values.
  static constexpr wide_type round_div_pow2(wide_type v) noexcept {
    if constexpr (FracBits == 0) {
      return v;
    } else {
      constexpr wide_type half = wide_type{1} << (FracBits - 1);
      if (v >= 0) return (v + half) >> FracBits;
      return -((-v + half) >> FracBits);
    }
  }

  static constexpr Guarded<Fixed> saturate(wide_type v) noexcept {
    if (v > wide_type{kRawMax}) return {max(), true};
    if (v < wide_type{kRawMin}) return {min(), true};
    return {from_raw(static_cast<storage_type>(v)), false};
  }

  static constexpr Guarded<Fixed> saturate64(std::int64_t v) noexcept {
    if (v > std::int64_t{kRawMax}) return {max(), true};
    if (v < std::int64_t{kRawMin}) return {min(), true};
    return {from_raw(static_cast<storage_type>(v)), false};
  }

  template <std::floating_point F>
  static constexpr Guarded<Fixed> from_floating(F x) noexcept {
    // Scaling by a power of two is exact (it can only overflow to Inf, which saturates).
    const F scaled = x * static_cast<F>(kOne);
    const Guarded<std::int64_t> r = saturate_to_range(scaled, kRawMin, kRawMax);
    return {from_raw(static_cast<storage_type>(r.value)), r.intervened};
  }

  storage_type raw_ = 0;
};

using q7 = Fixed<1, 7>;
using q15 = Fixed<1, 15>;
using q31 = Fixed<1, 31>;
using q8_8 = Fixed<8, 8>;
using q16_16 = Fixed<16, 16>;

static_assert(sizeof(q15) == 2 && sizeof(q31) == 4 && sizeof(q16_16) == 4);
static_assert(std::is_trivially_copyable_v<q31>);

}  // namespace windhover::math
