// The rotors' effect on the airframe, eq. (9) of the paper: from the four rotor speeds to the
// inputs u1..u4 of the dynamics (10)-(15), with the plant's own rotor numbering and signs.
// The firmware's mixer inverts its own copy of (9); a per-axis test pins the two together
// (tests/sitl/test_rotor_map.cpp), so a wrong sign or rotor order in either fails it
// instead of changing the physics the same way.
//
//   u1 = W1 + W2 + W3 + W4   collective: thrust b u1 [N]
//   u2 = W4 - W2             roll:  torque l b u2 about X (rotor 4 up, rotor 2 down)
//   u3 = W3 - W1             pitch: torque l b u3 about Y (rotor 3 up, rotor 1 down)
//   u4 = W1 - W2 + W3 - W4   yaw:   torque d u4 about Z (rotors 1, 3 against 2, 4)
//
// with W_i = Omega_i |Omega_i| (a reversed rotor pushes the other way). The paper's (7)
// writes the yaw torque with the opposite sign; (9) and (12), which its simulations use, are
// what is modelled.
#pragma once

#include <array>

namespace windhover::sitl {

using RotorSpeeds = std::array<double, 4>;  ///< Omega_1..Omega_4 [rad/s], signed
using RotorInputs = std::array<double, 4>;  ///< u1..u4 of (9) [rad^2/s^2]

RotorInputs rotor_inputs(const RotorSpeeds& omega_radps) noexcept;

}  // namespace windhover::sitl
