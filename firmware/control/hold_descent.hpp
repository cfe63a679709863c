// The hold's controlled descent (the failsafe's kHold and kMotorStop levels, docs/failsafe.md):
// level attitude, horizontal velocity damped, vertical speed held at a set descent rate.
//
// The vertical loop is a PI on the speed error on top of the Z PID's integral, so a mass the
// estimates do not know (a payload) is still carried down at the set speed:
//   rX = -k vX,   rY = -k vY,   rZ = k e + I_hold + I_z,   e = -v_descent - vZ,
//   I_hold(k+1) = clamp(I_hold(k) + Ki Ts e, -g, g)   (only while integrating).
// The accelerations go to the position laws (18)-(20) like the PIDs' outputs.
#pragma once

#include <array>

#include "firmware/math/real.hpp"

namespace windhover::control {

struct HoldDescentGains {
  Real descent_mps = 1.0;            ///< controlled descent speed [m/s]
  Real velocity_gain_ps = 2.0;       ///< velocity loop gain k [1/s]
  Real velocity_integral_ps2 = 1.0;  ///< vertical speed integral gain Ki [1/s^2]
};

/// Acceleration commands [m/s^2] for the position laws.
struct HoldCommand {
  Real rx_mps2 = 0.0;
  Real ry_mps2 = 0.0;
  Real rz_mps2 = 0.0;
};

class HoldDescent {
 public:
  HoldDescent() = default;
  HoldDescent(const HoldDescentGains& gains, Real ts_s) noexcept : gains_(gains), ts_s_(ts_s) {}

  /// One sample: vel_mps the measured velocity [m/s], z_integral_mps2 the Z PID's integral
  /// (carried, not changed); integrate = false holds the speed integral (a predicted tick).
  HoldCommand update(const std::array<Real, 3>& vel_mps, Real z_integral_mps2,
                     bool integrate) noexcept;

  /// The vertical speed integral I_hold [m/s^2], bounded by g.
  [[nodiscard]] Real integral_mps2() const noexcept { return integral_mps2_; }

 private:
  HoldDescentGains gains_{};
  Real ts_s_ = Real(0.01);
  Real integral_mps2_ = 0.0;
};

}  // namespace windhover::control
