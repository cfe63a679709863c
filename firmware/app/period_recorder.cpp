#include "firmware/app/period_recorder.hpp"

#include "firmware/can/esc_scaling.hpp"
#include "firmware/control/mixer.hpp"

namespace windhover::app {

Real u1_of_commands(const std::array<std::int16_t, 4>& cmd, Real omega_max_radps) noexcept {
  control::RotorSpeeds sent{};
  for (std::size_t i = 0; i < 4; ++i) {
    sent[i] = static_cast<Real>(
        can::cmd_to_rotor_speed(cmd[i], static_cast<double>(omega_max_radps)));
  }
  return control::control_from_rotor_speeds(sent)[0];
}

void PeriodRecorder::begin(Real roll_rad, Real pitch_rad, const std::array<std::int16_t, 4>& esc_cmd,
                           Real mass_est_kg) noexcept {
  d_.roll_start_rad = roll_rad;
  d_.pitch_start_rad = pitch_rad;
  d_.u1_rad2ps2 = u1_of_commands(esc_cmd, omega_max_radps_);
  d_.mass_est_kg = mass_est_kg;
  open_ = true;
}

const estimation::PeriodData* PeriodRecorder::end(const std::array<Real, 3>& acc_mps2, Real roll_rad,
                                                  Real pitch_rad) noexcept {
  if (!open_) return nullptr;
  open_ = false;
  for (std::size_t i = 0; i < 3; ++i) d_.acc_mps2[i] = acc_mps2[i];
  d_.roll_end_rad = roll_rad;
  d_.pitch_end_rad = pitch_rad;
  return &d_;
}

}  // namespace windhover::app
