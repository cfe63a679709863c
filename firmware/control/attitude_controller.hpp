// Attitude loop: roll / pitch / yaw PIDs give angular acceleration commands; the
// compensation terms of (10)-(12) invert the rotational model into u2, u3, u4.
#pragma once

#include <array>

#include "firmware/control/pid.hpp"
#include "firmware/control/vehicle.hpp"

namespace windhover::control {

struct AttitudeSetpoint {
  Real roll_rad = 0.0;
  Real pitch_rad = 0.0;
  Real yaw_rad = 0.0;
};

struct AttitudeState {
  std::array<Real, 3> att_rad{};     ///< roll, pitch, yaw
  std::array<Real, 3> rate_radps{};  ///< roll, pitch, yaw rates
};

/// u2, u3, u4 in rad^2/s^2 (differences of squared rotor speeds, eq. 9).
struct TorqueCommand {
  Real u2 = 0.0;
  Real u3 = 0.0;
  Real u4 = 0.0;
};

class AttitudeController {
 public:
  AttitudeController(const VehicleParams& vehicle, const CascadeGains& gains, Real ts_s) noexcept;
  /// integrate = false holds the PID integrators (predicted state).
  TorqueCommand update(const AttitudeSetpoint& sp, const AttitudeState& state,
                       bool integrate = true) noexcept;
  void reset() noexcept;
  /// Rebuilds the PIDs' derivative memory as if the last setpoint had been compared with the
  /// attitude one period before `state`, extrapolated back with its rates.
  void rebase(const AttitudeState& state) noexcept;
  /// The angular acceleration commands of the last update: roll, pitch, yaw [rad/s^2].
  [[nodiscard]] const std::array<Real, 3>& last_acc_cmd_radps2() const noexcept { return acc_cmd_; }

 private:
  VehicleParams v_;
  Pid roll_;
  Pid pitch_;
  Pid yaw_;
  std::array<Real, 3> acc_cmd_{};
  AttitudeSetpoint last_sp_{};
  Real ts_s_;
};

}  // namespace windhover::control
