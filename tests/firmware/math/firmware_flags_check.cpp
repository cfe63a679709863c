// Compile-only check: the math headers build alone and together under the firmware's flags
// (-fno-exceptions -fno-rtti, via windhover_firmware_flags) and the project's warnings, and
// their core is usable in constant expressions. Linked into nothing.
#include "firmware/math/fixed.hpp"
#include "firmware/math/guarded.hpp"
#include "firmware/math/saturate.hpp"

#if defined(__cpp_exceptions) || defined(__GXX_RTTI)
#error "windhover_firmware_flags should disable exceptions and RTTI here"
#endif

namespace windhover::math {
namespace {

static_assert(q15::mul(q15::min(), q15::min()).value == q15::max());
static_assert(q31::div(q31(0.5), q31{}).intervened);
static_assert(saturate_signed_bits<14>(8191.5).value == 8191);
static_assert(safe_div(1.0, 0.0, 0.0).intervened);

}  // namespace

// Keeps the instantiations alive so the compiler checks their bodies.
std::int32_t firmware_flags_check(float x, std::uint32_t& interventions) noexcept {
  const q16_16 a = counted(q16_16::from_float(x), interventions);
  const q16_16 b = counted(q16_16::div(a, q16_16(3.0F)), interventions);
  return counted(saturate_signed_bits<24>(b.to_float()), interventions) +
         static_cast<std::int32_t>(counted(saturate_unsigned_bits<24>(x), interventions));
}

}  // namespace windhover::math
