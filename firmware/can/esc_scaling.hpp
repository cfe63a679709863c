// Rotor speed <-> DroneCAN RawCommand scaling, shared by the flight task (encode) and the
// plant's ESC model (decode) so both sides agree on the exact integer mapping.
#pragma once

#include <cstdint>

#include "firmware/math/guarded.hpp"

namespace windhover::can {

inline constexpr double kEscCmdFullScale = 8191.0;  ///< RawCommand value at +omega_max

/// round(omega / omega_max * 8191), ties away from zero, saturated to int14 [-8192, 8191];
/// negative = reverse rotation. intervened = saturated, NaN (-> 0), +-Inf (-> limit), or
/// omega_max not a finite positive number (-> 0).
/// @param omega_radps rotor speed [rad/s]; @param omega_max_radps speed at full scale [rad/s]
math::Guarded<std::int16_t> rotor_speed_to_cmd(double omega_radps,
                                               double omega_max_radps) noexcept;

/// cmd / 8191 * omega_max [rad/s]. The int14 range is asymmetric: -8192 maps to
/// -8192/8191 * omega_max, about 0.012 % beyond -omega_max; rotor_speed_to_cmd(-omega_max)
/// gives -8191, so -8192 only appears after saturation.
double cmd_to_rotor_speed(std::int16_t cmd, double omega_max_radps) noexcept;

}  // namespace windhover::can
