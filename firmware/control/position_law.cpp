#include "firmware/control/position_law.hpp"

#include <cmath>

#include "firmware/math/elementary.hpp"

namespace windhover::control {

math::Guarded<Real> collective_command(Real rz_mps2, Real mass_est_kg,
                                         Real thrust_coeff_Ns2, Real tilt_cosine) noexcept {
  const Real upright = (rz_mps2 + kGravity_mps2) * mass_est_kg / thrust_coeff_Ns2;
  // First branch of (18) when the cosine product is (near) zero or not finite.
  return math::safe_div(upright, tilt_cosine, upright, kMinTiltCosine);
}

namespace {

// asin(num / den) with the two guards of (19)/(20): zero denominator holds `previous`,
// an argument outside [-1, 1] is clamped.
math::Guarded<Real> guarded_asin_ratio(Real num, Real den, Real previous) noexcept {
  const math::Guarded<Real> ratio = math::safe_div(num, den, Real(0.0), kMinThrust_N);
  if (ratio.intervened) return {previous, true};
  return math::safe_asin(ratio.value);
}

}  // namespace

math::Guarded<Real> roll_reference(Real ry_mps2, Real dist_y_est_mps2, Real mass_est_kg,
                                     Real thrust_N, Real previous_rad) noexcept {
  return guarded_asin_ratio((ry_mps2 + dist_y_est_mps2) * mass_est_kg, thrust_N, previous_rad);
}

math::Guarded<Real> pitch_reference(Real rx_mps2, Real dist_x_est_mps2, Real mass_est_kg,
                                      Real thrust_N, Real cos_roll,
                                      Real previous_rad) noexcept {
  // theta_R = -asin(a)  <=>  asin(-a); the held value is the previous theta_R itself.
  return guarded_asin_ratio(-(rx_mps2 + dist_x_est_mps2) * mass_est_kg, thrust_N * cos_roll,
                            previous_rad);
}

PositionLawOutput PositionLaw::update(const PositionLawInput& in) noexcept {
  PositionLawOutput out;
  const Real cos_roll = math::cos(in.roll_prev_rad);
  const Real tilt_cosine = math::cos(in.pitch_prev_rad) * cos_roll;
  const math::Guarded<Real> u1 = collective_command(in.rz_mps2, in.mass_est_kg, b_, tilt_cosine);
  out.u1_rad2ps2 = u1.value;
  out.tilt_singular = u1.intervened;

  const Real thrust_N = b_ * u1.value;
  const math::Guarded<Real> roll =
      roll_reference(in.ry_mps2, in.dist_y_est_mps2, in.mass_est_kg, thrust_N, roll_ref_rad_);
  const math::Guarded<Real> pitch = pitch_reference(
      in.rx_mps2, in.dist_x_est_mps2, in.mass_est_kg, thrust_N, cos_roll, pitch_ref_rad_);
  roll_ref_rad_ = roll.value;
  pitch_ref_rad_ = pitch.value;
  out.roll_ref_rad = roll.value;
  out.pitch_ref_rad = pitch.value;
  out.roll_guarded = roll.intervened;
  out.pitch_guarded = pitch.intervened;
  return out;
}

}  // namespace windhover::control
