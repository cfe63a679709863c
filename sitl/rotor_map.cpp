#include "sitl/rotor_map.hpp"

#include <cmath>

namespace windhover::sitl {

RotorInputs rotor_inputs(const RotorSpeeds& omega) noexcept {
  const double w1 = omega[0] * std::fabs(omega[0]);
  const double w2 = omega[1] * std::fabs(omega[1]);
  const double w3 = omega[2] * std::fabs(omega[2]);
  const double w4 = omega[3] * std::fabs(omega[3]);
  return {w1 + w2 + w3 + w4, w4 - w2, w3 - w1, w1 - w2 + w3 - w4};
}

}  // namespace windhover::sitl
