#include "tools/lib/report/qformat_table.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string_view>

#include "firmware/math/fixed.hpp"
#include "firmware/math/saturate.hpp"

namespace windhover::tools {

namespace {

using namespace windhover::math;

__attribute__((format(printf, 2, 3))) void appendf(std::string& out, const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  if (n > 0) out.append(buf, static_cast<std::size_t>(n) < sizeof buf ? static_cast<std::size_t>(n) : sizeof buf - 1);
}

/// Shortest decimal that reads back as exactly x.
std::string dec(double x) {
  for (int digits = 1; digits <= 17; ++digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) return buf;
  }
  return "?";
}

std::string pow2(int e) {
  std::string s;
  appendf(s, "2^%d", e);
  return s;
}

template <class T>
void q_row(std::string& out, const char* alias) {
  constexpr int I = T::kIntBits;
  constexpr int F = T::kFracBits;
  const std::string lo = "-" + pow2(I - 1);
  const std::string hi = pow2(I - 1) + " - " + pow2(-F);
  appendf(out, "| `%s` | Q%d.%d | int%d | %s = %s | %s = %s | %s = %s | %s |\n", alias, I, F,
          T::kTotalBits, lo.c_str(), dec(T::kMinValue).c_str(), hi.c_str(),
          dec(T::kMaxValue).c_str(), pow2(-F).c_str(), dec(T::kResolution).c_str(),
          T::kTotalBits <= std::numeric_limits<float>::digits ? "exact" : "rounded");
}

template <class T>
void q_edge_row(std::string& out, const char* alias) {
  const auto v = [](const Guarded<T>& g) {
    return dec(g.value.to_double()) + (g.intervened ? " (flagged)" : "");
  };
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  appendf(out, "| `%s` | %s | %s | %s | %s | %s | %s |\n", alias,
          v(T::mul(T::min(), T::min())).c_str(), v(T::neg(T::min())).c_str(),
          v(T::div(T::epsilon(), T{})).c_str(), v(T::from_double(kNan)).c_str(),
          v(T::from_double(kInf)).c_str(), v(T::from_double(-kInf)).c_str());
}

struct IntRow {
  const char* name;
  std::int64_t lo;
  std::int64_t hi;
  Guarded<std::int64_t> (*conv)(double);
};

template <class I>
Guarded<std::int64_t> via_cast(double x) {
  const auto g = saturate_cast<I>(x);
  return {static_cast<std::int64_t>(g.value), g.intervened};
}
template <unsigned Bits>
Guarded<std::int64_t> via_signed(double x) {
  const auto g = saturate_signed_bits<Bits>(x);
  return {g.value, g.intervened};
}
template <unsigned Bits>
Guarded<std::int64_t> via_unsigned(double x) {
  const auto g = saturate_unsigned_bits<Bits>(x);
  return {static_cast<std::int64_t>(g.value), g.intervened};
}

std::string int_result(const Guarded<std::int64_t>& g) {
  std::string s;
  appendf(s, "%lld%s", static_cast<long long>(g.value), g.intervened ? " (flagged)" : "");
  return s;
}

void int_row(std::string& out, const IntRow& r, const char* call) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double lo = static_cast<double>(r.lo);
  const double hi = static_cast<double>(r.hi);
  // The accepted interval is (lo - 0.5, hi + 0.5): check it against the function itself.
  const bool open_ends = r.conv(lo - 0.5).intervened && r.conv(hi + 0.5).intervened &&
                         !r.conv(std::nextafter(lo - 0.5, 0.0)).intervened &&
                         !r.conv(std::nextafter(hi + 0.5, 0.0)).intervened;
  appendf(out, "| %s | `%s` | [%lld, %lld] | %s | %s | %s | %s |\n", r.name, call,
          static_cast<long long>(r.lo), static_cast<long long>(r.hi),
          open_ends ? "(min - 0.5, max + 0.5)" : "CHECK FAILED", int_result(r.conv(kNan)).c_str(),
          int_result(r.conv(kInf)).c_str(), int_result(r.conv(-kInf)).c_str());
}

}  // namespace

std::string qformat_table() {
  std::string out;
  out += "Fixed-point formats (`firmware/math/fixed.hpp`, `Fixed<IntBits, FracBits>`, IntBits "
         "includes the sign bit; value = raw * resolution):\n\n";
  out += "| type | Q(int.frac), sign in int | storage | min | max | resolution (1 ulp) | to_float |\n";
  out += "|---|---|---|---|---|---|---|\n";
  q_row<q7>(out, "q7");
  q_row<q15>(out, "q15");
  q_row<q31>(out, "q31");
  q_row<q8_8>(out, "q8_8");
  q_row<q16_16>(out, "q16_16");
  out += "\nEdge results, computed by calling each operation:\n\n";
  out += "| type | min * min | -min | eps / 0 | from_double(NaN) | from_double(+Inf) | "
         "from_double(-Inf) |\n";
  out += "|---|---|---|---|---|---|---|\n";
  q_edge_row<q7>(out, "q7");
  q_edge_row<q15>(out, "q15");
  q_edge_row<q31>(out, "q31");
  q_edge_row<q8_8>(out, "q8_8");
  q_edge_row<q16_16>(out, "q16_16");
  out += "\nBehaviour of every format (`windhover::math::fixed_policy`):\n\n";
  out += "| operation | rule |\n|---|---|\n";
  appendf(out, "| mul, div, from_double, from_float | rounding %.*s |\n",
          static_cast<int>(fixed_policy::kRounding.size()), fixed_policy::kRounding.data());
  const auto rule = [&out](const char* op, std::string_view s) {
    appendf(out, "| %s | %.*s |\n", op, static_cast<int>(s.size()), s.data());
  };
  rule("add, sub, mul, div, neg, abs", fixed_policy::kSaturation);
  rule("div by 0", fixed_policy::kDivByZero);
  rule("neg, abs", fixed_policy::kNegation);
  rule("from_double, from_float", fixed_policy::kFromFloat);
  rule("from(other Q format)", fixed_policy::kFromFixed);
  rule("to_double", fixed_policy::kToDouble);
  rule("to_float", fixed_policy::kToFloat);

  out += "\nSaturating float -> integer conversions (`firmware/math/saturate.hpp`), round to "
         "nearest, ties away from zero; results computed by calling each function:\n\n";
  out += "| width | call | range | accepted unflagged | NaN | +Inf | -Inf |\n";
  out += "|---|---|---|---|---|---|---|\n";
  int_row(out, {"int8", INT8_MIN, INT8_MAX, &via_cast<std::int8_t>}, "saturate_cast<int8_t>");
  int_row(out, {"uint8", 0, UINT8_MAX, &via_cast<std::uint8_t>}, "saturate_cast<uint8_t>");
  int_row(out, {"int14", kSignedBitsMin<14>, kSignedBitsMax<14>, &via_signed<14>},
          "saturate_signed_bits<14>");
  int_row(out, {"int16", INT16_MIN, INT16_MAX, &via_cast<std::int16_t>}, "saturate_cast<int16_t>");
  int_row(out, {"uint16", 0, UINT16_MAX, &via_cast<std::uint16_t>}, "saturate_cast<uint16_t>");
  int_row(out, {"int24", kSignedBitsMin<24>, kSignedBitsMax<24>, &via_signed<24>},
          "saturate_signed_bits<24>");
  int_row(out, {"uint24", 0, kUnsignedBitsMax<24>, &via_unsigned<24>},
          "saturate_unsigned_bits<24>");
  int_row(out, {"int32", INT32_MIN, INT32_MAX, &via_cast<std::int32_t>}, "saturate_cast<int32_t>");
  int_row(out, {"uint32", 0, UINT32_MAX, &via_cast<std::uint32_t>}, "saturate_cast<uint32_t>");
  return out;
}

}  // namespace windhover::tools
