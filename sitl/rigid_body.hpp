// Quadrotor dynamics of the paper: (10)-(12) rotational, (31)-(33) translational with the
// total mass, plus the wind disturbance accelerations of (37)-(39).
#pragma once

#include <array>

#include "sitl/airframe.hpp"
#include "sitl/rotor_map.hpp"

namespace windhover::sitl {

/// x = [X Y Z, Xdot Ydot Zdot, phi theta psi, phidot thetadot psidot] (SI, rad).
/// The paper's model writes the rotational dynamics in Euler-angle rates, which this state
/// keeps; the sensor model reports them as body rates (a small-angle identification).
struct State {
  std::array<double, 3> pos_m{};
  std::array<double, 3> vel_mps{};
  std::array<double, 3> att_rad{};
  std::array<double, 3> rate_radps{};
};

struct StateDerivative {
  std::array<double, 3> vel_mps{};
  std::array<double, 3> acc_mps2{};
  std::array<double, 3> rate_radps{};
  std::array<double, 3> ang_acc_radps2{};
};

/// Inputs held constant over an integration step.
struct Forces {
  RotorInputs u{};                          ///< u1..u4 of (9) from the actual rotor speeds
  double mass_kg = 0.0;                     ///< m + dist_m (34)
  std::array<double, 3> dist_mps2{};        ///< dist_w X, Y, Z of (37)-(39)
};

StateDerivative derivative(const State& x, const Forces& f, const Airframe& a) noexcept;

/// x + h * d
State advance(const State& x, const StateDerivative& d, double h_s) noexcept;

}  // namespace windhover::sitl
