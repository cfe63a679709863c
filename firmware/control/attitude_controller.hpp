// Attitude loop: roll / pitch / yaw PIDs give angular acceleration commands; the
// compensation terms of (10)-(12) invert the rotational model into u2, u3, u4. The D terms
// take the measured rates (the mean of the last two samples) against the setpoints' rate
// (control/pid.hpp, ReferenceRate), never a difference of measured angles.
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
  /// After a tick this loop did not observe (or predicted): the next rates are not averaged
  /// with the last ones (a prediction, or from before the gap); the D term takes this sample's
  /// rate alone, as the old rebuilt memory `setpoint_prev - (angle - rate Ts)` did.
  void rebase() noexcept;
  /// The angular acceleration commands of the last update: roll, pitch, yaw [rad/s^2].
  [[nodiscard]] const std::array<Real, 3>& last_acc_cmd_radps2() const noexcept { return acc_cmd_; }

 private:
  VehicleParams v_;
  Pid roll_;
  Pid pitch_;
  Pid yaw_;
  ReferenceRate roll_ref_rate_;
  ReferenceRate pitch_ref_rate_;
  ReferenceRate yaw_ref_rate_;
  Real yaw_previous_sp_rad_ = 0.0;  ///< for the wrapped yaw setpoint step
  std::array<Real, 3> previous_rate_radps_{};  ///< the last sample's rates
  bool rates_primed_ = false;
  std::array<Real, 3> acc_cmd_{};
};

}  // namespace windhover::control
