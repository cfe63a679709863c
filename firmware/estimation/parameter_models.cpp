#include "firmware/estimation/parameter_models.hpp"

#include <cmath>

#include "firmware/math/elementary.hpp"

#include "firmware/math/guarded.hpp"

namespace windhover::estimation {

namespace {

Real mean_cc(const PeriodData& d) noexcept {
  return Real(0.5) * (math::cos(d.pitch_start_rad) * math::cos(d.roll_start_rad) +
                math::cos(d.pitch_end_rad) * math::cos(d.roll_end_rad));
}
Real mean_sc(const PeriodData& d) noexcept {
  return Real(0.5) * (math::sin(d.pitch_start_rad) * math::cos(d.roll_start_rad) +
                math::sin(d.pitch_end_rad) * math::cos(d.roll_end_rad));
}
Real mean_s_roll(const PeriodData& d) noexcept {
  return Real(0.5) * (math::sin(d.roll_start_rad) + math::sin(d.roll_end_rad));
}

Target classify(Real v, Real limit_lo, Real limit_hi) noexcept {
  if (!std::isfinite(v)) return {Real(0.0), TargetStatus::kNonFinite};
  if (v < limit_lo || v > limit_hi) return {v, TargetStatus::kImplausible};
  return {v, TargetStatus::kValid};
}

Target dist_target(Real trig, Real acc, const PeriodData& d, const ModelLimits& lim) noexcept {
  if (!(d.mass_est_kg > Real(0.0))) return {Real(0.0), TargetStatus::kSingular};
  const math::Guarded<Real> specific =
      math::safe_div(lim.thrust_coeff * d.u1_rad2ps2, d.mass_est_kg, Real(0.0));
  if (specific.intervened) return {Real(0.0), TargetStatus::kSingular};
  return classify(trig * specific.value - acc, -lim.dist_max_mps2, lim.dist_max_mps2);
}

}  // namespace

Target mass_target(const PeriodData& d, const ModelLimits& lim) noexcept {
  const Real num = lim.thrust_coeff * d.u1_rad2ps2 * mean_cc(d);
  const Real den = d.acc_mps2[2] + lim.gravity_mps2;
  if (!(num > Real(0.0)) || !(std::fabs(den) >= lim.min_specific_force_mps2)) {
    return {Real(0.0), TargetStatus::kSingular};
  }
  return classify(num / den, lim.mass_min_kg, lim.mass_max_kg);
}

Real mean_cos_tilt(const PeriodData& d) noexcept { return mean_cc(d); }

Target dist_x_target(const PeriodData& d, const ModelLimits& lim) noexcept {
  return dist_target(-mean_sc(d), d.acc_mps2[0], d, lim);
}

Target dist_y_target(const PeriodData& d, const ModelLimits& lim) noexcept {
  return dist_target(mean_s_roll(d), d.acc_mps2[1], d, lim);
}

}  // namespace windhover::estimation
