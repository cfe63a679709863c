#include "firmware/can/esc_scaling.hpp"

#include <cmath>

#include "firmware/math/saturate.hpp"

namespace windhover::can {

math::Guarded<std::int16_t> rotor_speed_to_cmd(double omega_radps,
                                               double omega_max_radps) noexcept {
  if (!std::isfinite(omega_max_radps) || !(omega_max_radps > 0.0)) return {0, true};
  // +-Inf / omega_max stays +-Inf and NaN stays NaN: saturate_signed_bits handles both.
  const auto g = math::saturate_signed_bits<14>(omega_radps / omega_max_radps * kEscCmdFullScale);
  return {static_cast<std::int16_t>(g.value), g.intervened};
}

double cmd_to_rotor_speed(std::int16_t cmd, double omega_max_radps) noexcept {
  return static_cast<double>(cmd) / kEscCmdFullScale * omega_max_radps;
}

}  // namespace windhover::can
