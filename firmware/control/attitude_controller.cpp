#include "firmware/control/attitude_controller.hpp"

#include "firmware/math/guarded.hpp"

namespace windhover::control {

AttitudeController::AttitudeController(const VehicleParams& vehicle, const CascadeGains& gains,
                                       Real ts_s) noexcept
    : v_(vehicle), roll_(gains.roll, ts_s), pitch_(gains.pitch, ts_s), yaw_(gains.yaw, ts_s),
      roll_ref_rate_(gains.attitude_ref_rate_n_radps, ts_s),
      pitch_ref_rate_(gains.attitude_ref_rate_n_radps, ts_s),
      yaw_ref_rate_(gains.attitude_ref_rate_n_radps, ts_s) {}

void AttitudeController::rebase() noexcept {
  // The setpoints are computed every tick, predicted ones included, so their last value is
  // one period old and stays; the last rates may be a prediction or from before the gap.
  rates_primed_ = false;
}

TorqueCommand AttitudeController::update(const AttitudeSetpoint& sp,
                                         const AttitudeState& s, bool integrate) noexcept {
  const Real p = s.rate_radps[0];
  const Real q = s.rate_radps[1];
  const Real r = s.rate_radps[2];
  // Angular acceleration commands [rad/s^2]; the yaw error is wrapped so that a reference
  // across +-pi takes the short way round.
  // The D terms: the setpoints' rate (ReferenceRate) minus the measured rate, never a
  // difference of measured angles.
  const Real roll_ref_rate = roll_ref_rate_.update(sp.roll_rad);
  const Real pitch_ref_rate = pitch_ref_rate_.update(sp.pitch_rad);
  const Real yaw_ref_rate = yaw_ref_rate_.update_delta(
      sp.yaw_rad, math::wrap_pi(sp.yaw_rad - yaw_previous_sp_rad_).value);
  yaw_previous_sp_rad_ = sp.yaw_rad;
  // The measured side over the same period as the setpoint's difference: the mean of this
  // and the last sample's rates, which is (angle_k - angle_{k-1}) / Ts exactly for a constant
  // angular acceleration, without differencing the noisy angles.
  if (!rates_primed_) previous_rate_radps_ = s.rate_radps;
  rates_primed_ = true;
  const Real roll_rate = Real(0.5) * (p + previous_rate_radps_[0]);
  const Real pitch_rate = Real(0.5) * (q + previous_rate_radps_[1]);
  const Real yaw_rate = Real(0.5) * (r + previous_rate_radps_[2]);
  previous_rate_radps_ = s.rate_radps;
  const Real roll_acc = roll_.update(sp.roll_rad - s.att_rad[0], roll_ref_rate - roll_rate, integrate);
  const Real pitch_acc =
      pitch_.update(sp.pitch_rad - s.att_rad[1], pitch_ref_rate - pitch_rate, integrate);
  const Real yaw_acc =
      yaw_.update(math::wrap_pi(sp.yaw_rad - s.att_rad[2]).value, yaw_ref_rate - yaw_rate, integrate);
  acc_cmd_ = {roll_acc, pitch_acc, yaw_acc};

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
  roll_ref_rate_.reset();
  pitch_ref_rate_.reset();
  yaw_ref_rate_.reset();
  yaw_previous_sp_rad_ = 0.0;
  previous_rate_radps_ = {};
  rates_primed_ = false;
  acc_cmd_ = {};
}

}  // namespace windhover::control
