// The record of one control period [t_{i-1}, t_i] the estimators learn from
// (estimation::PeriodData), built in one place for the flight task (in flight) and for
// windhover-train (from a recorded flight), so both feed the networks the same quantities:
// the attitude at both ends, the mean acceleration over the period, u1 of (9) of the rotor
// speeds the ESCs decode from the RawCommand values actually sent, and the mass estimate the
// controller used.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/estimation/parameter_models.hpp"
#include "firmware/math/real.hpp"

namespace windhover::app {

/// u1 of (9) for the rotor speeds the ESCs make of these RawCommand values [rad^2/s^2].
Real u1_of_commands(const std::array<std::int16_t, 4>& esc_cmd, Real omega_max_radps) noexcept;

class PeriodRecorder {
 public:
  explicit PeriodRecorder(Real omega_max_radps) noexcept : omega_max_radps_(omega_max_radps) {}

  /// A commanded period starts at t_{i-1}: the attitude then, the RawCommand values sent for
  /// the period, the mass estimate the controller used for them.
  void begin(Real roll_rad, Real pitch_rad, const std::array<std::int16_t, 4>& esc_cmd,
             Real mass_est_kg) noexcept;
  /// The period that starts was not commanded (no snapshot, or the command was not sent): it
  /// gives no record.
  void skip() noexcept { open_ = false; }
  /// The period ends at t_i with this mean acceleration over it and this attitude. The record,
  /// or null when the period was not commanded. Valid until the next call.
  [[nodiscard]] const estimation::PeriodData* end(const std::array<Real, 3>& acc_mps2,
                                                  Real roll_rad, Real pitch_rad) noexcept;

 private:
  Real omega_max_radps_;
  estimation::PeriodData d_{};
  bool open_ = false;
};

}  // namespace windhover::app
