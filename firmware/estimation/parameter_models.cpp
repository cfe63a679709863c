#include "firmware/estimation/parameter_models.hpp"

#include <cmath>

#include "firmware/math/guarded.hpp"

namespace windhover::estimation {

namespace {

double mean_cc(const PeriodData& d) noexcept {
  return 0.5 * (std::cos(d.pitch_start_rad) * std::cos(d.roll_start_rad) +
                std::cos(d.pitch_end_rad) * std::cos(d.roll_end_rad));
}
double mean_sc(const PeriodData& d) noexcept {
  return 0.5 * (std::sin(d.pitch_start_rad) * std::cos(d.roll_start_rad) +
                std::sin(d.pitch_end_rad) * std::cos(d.roll_end_rad));
}
double mean_s_roll(const PeriodData& d) noexcept {
  return 0.5 * (std::sin(d.roll_start_rad) + std::sin(d.roll_end_rad));
}

Target classify(double v, double limit_lo, double limit_hi) noexcept {
  if (!std::isfinite(v)) return {0.0, TargetStatus::kNonFinite};
  if (v < limit_lo || v > limit_hi) return {v, TargetStatus::kImplausible};
  return {v, TargetStatus::kValid};
}

Target dist_target(double trig, double acc, const PeriodData& d, const ModelLimits& lim) noexcept {
  if (!(d.mass_est_kg > 0.0)) return {0.0, TargetStatus::kSingular};
  const math::Guarded<double> specific =
      math::safe_div(lim.thrust_coeff * d.u1_rad2ps2, d.mass_est_kg, 0.0);
  if (specific.intervened) return {0.0, TargetStatus::kSingular};
  return classify(trig * specific.value - acc, -lim.dist_max_mps2, lim.dist_max_mps2);
}

}  // namespace

Target mass_target(const PeriodData& d, const ModelLimits& lim) noexcept {
  const double num = lim.thrust_coeff * d.u1_rad2ps2 * mean_cc(d);
  const double den = d.acc_mps2[2] + lim.gravity_mps2;
  if (!(num > 0.0) || !(std::fabs(den) >= lim.min_specific_force_mps2)) {
    return {0.0, TargetStatus::kSingular};
  }
  return classify(num / den, lim.mass_min_kg, lim.mass_max_kg);
}

Target dist_x_target(const PeriodData& d, const ModelLimits& lim) noexcept {
  return dist_target(-mean_sc(d), d.acc_mps2[0], d, lim);
}

Target dist_y_target(const PeriodData& d, const ModelLimits& lim) noexcept {
  return dist_target(mean_s_roll(d), d.acc_mps2[1], d, lim);
}

}  // namespace windhover::estimation
