#include "firmware/control/position_law.hpp"

#include <cmath>

namespace windhover::control {

math::Guarded<double> collective_command(double rz_mps2, double mass_est_kg,
                                         double thrust_coeff_Ns2, double tilt_cosine) noexcept {
  const double upright = (rz_mps2 + kGravity_mps2) * mass_est_kg / thrust_coeff_Ns2;
  // First branch of (18) when the cosine product is (near) zero or not finite.
  return math::safe_div(upright, tilt_cosine, upright, kMinTiltCosine);
}

namespace {

// asin(num / den) with the two guards of (19)/(20): zero denominator holds `previous`,
// an argument outside [-1, 1] is clamped.
math::Guarded<double> guarded_asin_ratio(double num, double den, double previous) noexcept {
  const math::Guarded<double> ratio = math::safe_div(num, den, 0.0, kMinThrust_N);
  if (ratio.intervened) return {previous, true};
  return math::safe_asin(ratio.value);
}

}  // namespace

math::Guarded<double> roll_reference(double ry_mps2, double dist_y_est_mps2, double mass_est_kg,
                                     double thrust_N, double previous_rad) noexcept {
  return guarded_asin_ratio((ry_mps2 + dist_y_est_mps2) * mass_est_kg, thrust_N, previous_rad);
}

math::Guarded<double> pitch_reference(double rx_mps2, double dist_x_est_mps2, double mass_est_kg,
                                      double thrust_N, double cos_roll,
                                      double previous_rad) noexcept {
  // theta_R = -asin(a)  <=>  asin(-a); the held value is the previous theta_R itself.
  return guarded_asin_ratio(-(rx_mps2 + dist_x_est_mps2) * mass_est_kg, thrust_N * cos_roll,
                            previous_rad);
}

PositionLawOutput PositionLaw::update(const PositionLawInput& in) noexcept {
  PositionLawOutput out;
  const double cos_roll = std::cos(in.roll_prev_rad);
  const double tilt_cosine = std::cos(in.pitch_prev_rad) * cos_roll;
  const math::Guarded<double> u1 = collective_command(in.rz_mps2, in.mass_est_kg, b_, tilt_cosine);
  out.u1_rad2ps2 = u1.value;
  out.tilt_singular = u1.intervened;

  const double thrust_N = b_ * u1.value;
  const math::Guarded<double> roll =
      roll_reference(in.ry_mps2, in.dist_y_est_mps2, in.mass_est_kg, thrust_N, roll_ref_rad_);
  const math::Guarded<double> pitch = pitch_reference(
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
