// The parameter models of section 3.3: the targets the neural estimators learn.
//
// Everything refers to one control period [t_{i-1}, t_i]: the rotor command held over it
// (u1 of the speeds the ESCs were sent), the mean acceleration over it (what the sensor
// frames of t_i carry), and the attitude at its ends.
//
//  mass (from (33)):  Zdd = -g + c (b / m) u1   =>   m = b u1 c / (Zdd + g),  c = cos(theta) cos(phi)
//    (21) as printed, (Zdd + g) / (u1 c), is b / m, not m: docs/model.md.
//  X (22):  distX = -s_x b u1 / m_est - Xdd,   s_x = sin(theta) cos(phi)
//  Y (23):  distY =  sin(phi) b u1 / m_est - Ydd
//
// Because the acceleration is the period's mean, the attitude terms are the trapezoidal
// mean of their values at the two ends of the period (the paper's Simulink model sampled an
// instantaneous acceleration at t_{i-1} instead). A target whose model is singular or
// implausible is not a sample: it is reported invalid and the estimator drops and counts it.
#pragma once

#include <cstdint>

#include "firmware/math/real.hpp"

namespace windhover::estimation {

struct PeriodData {
  Real acc_mps2[3] = {Real(0.0), Real(0.0), Real(0.0)};  ///< mean inertial acceleration over the period
  Real roll_start_rad = 0.0;           ///< phi at t_{i-1}
  Real pitch_start_rad = 0.0;          ///< theta at t_{i-1}
  Real roll_end_rad = 0.0;             ///< phi at t_i
  Real pitch_end_rad = 0.0;            ///< theta at t_i
  Real u1_rad2ps2 = 0.0;               ///< (9) of the rotor speeds sent for the period
  Real mass_est_kg = 0.0;              ///< m_est the controller used for the period
};

enum class TargetStatus : std::uint8_t {
  kValid,
  kSingular,     ///< a denominator at or near zero (free fall, no thrust, no mass estimate)
  kImplausible,  ///< outside the physically possible range (model breakdown)
  kNonFinite,
};

struct Target {
  Real value = 0.0;
  TargetStatus status = TargetStatus::kSingular;
  [[nodiscard]] bool valid() const noexcept { return status == TargetStatus::kValid; }
};

struct ModelLimits {
  Real thrust_coeff = Real(3.13e-5);       ///< b [N s^2]
  Real gravity_mps2 = Real(9.81);
  Real min_specific_force_mps2 = 1.0;  ///< |Zdd + g| below this: (33) is singular
  Real mass_min_kg = 0.0;            ///< plausible total mass
  Real mass_max_kg = 0.0;
  Real dist_max_mps2 = 0.0;          ///< plausible |dist|
};

Target mass_target(const PeriodData& d, const ModelLimits& lim) noexcept;
/// c = cos(theta) cos(phi) of the period (the mean of its ends), the factor of u1 in (33).
Real mean_cos_tilt(const PeriodData& d) noexcept;
Target dist_x_target(const PeriodData& d, const ModelLimits& lim) noexcept;
Target dist_y_target(const PeriodData& d, const ModelLimits& lim) noexcept;

}  // namespace windhover::estimation
