#include "firmware/control/attitude_controller.hpp"

#include "firmware/math/guarded.hpp"

namespace windhover::control {

AttitudeController::AttitudeController(const VehicleParams& vehicle, const CascadeGains& gains,
                                       Real ts_s) noexcept
    : v_(vehicle), roll_(gains.roll, ts_s), pitch_(gains.pitch, ts_s), yaw_(gains.yaw, ts_s),
      ts_s_(ts_s) {}

void AttitudeController::rebase(const AttitudeState& s) noexcept {
  roll_.set_previous_error(last_sp_.roll_rad - (s.att_rad[0] - s.rate_radps[0] * ts_s_));
  pitch_.set_previous_error(last_sp_.pitch_rad - (s.att_rad[1] - s.rate_radps[1] * ts_s_));
  yaw_.set_previous_error(
      math::wrap_pi(last_sp_.yaw_rad - (s.att_rad[2] - s.rate_radps[2] * ts_s_)).value);
}

TorqueCommand AttitudeController::update(const AttitudeSetpoint& sp,
                                         const AttitudeState& s, bool integrate) noexcept {
  const Real p = s.rate_radps[0];
  const Real q = s.rate_radps[1];
  const Real r = s.rate_radps[2];
  // Angular acceleration commands [rad/s^2]; the yaw error is wrapped so that a reference
  // across +-pi takes the short way round.
  const Real roll_acc = roll_.update(sp.roll_rad - s.att_rad[0], integrate);
  const Real pitch_acc = pitch_.update(sp.pitch_rad - s.att_rad[1], integrate);
  const Real yaw_acc = yaw_.update(math::wrap_pi(sp.yaw_rad - s.att_rad[2]).value, integrate);
  acc_cmd_ = {roll_acc, pitch_acc, yaw_acc};
  last_sp_ = sp;

  const Real lb = v_.arm_m * v_.thrust_coeff_Ns2;
  TorqueCommand u;
  // (10)-(12) solved for u: remove the gyroscopic coupling, divide by the control gain.
  u.u2 = (roll_acc - q * r * (v_.iyy_kgm2 - v_.izz_kgm2) / v_.ixx_kgm2) * v_.ixx_kgm2 / lb;
  u.u3 = (pitch_acc - p * r * (v_.izz_kgm2 - v_.ixx_kgm2) / v_.iyy_kgm2) * v_.iyy_kgm2 / lb;
  u.u4 = (yaw_acc - p * q * (v_.ixx_kgm2 - v_.iyy_kgm2) / v_.izz_kgm2) * v_.izz_kgm2 /
         v_.drag_coeff_Nms2;
  return u;
}

void AttitudeController::reset() noexcept {
  roll_.reset();
  pitch_.reset();
  yaw_.reset();
  acc_cmd_ = {};
  last_sp_ = {};
}

}  // namespace windhover::control
