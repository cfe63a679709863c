#include "sitl/payload.hpp"

#include <cmath>

#include "sitl/breakpoints.hpp"

namespace windhover::sitl {

double total_mass_kg(PayloadProfile p, double m, double t) noexcept {
  return total_mass_kg(PayloadParams{p}, m, t);
}

double total_mass_kg(const PayloadParams& p, double m, double t) noexcept {
  const double added = std::isfinite(p.added_kg) ? p.added_kg : p.added_ratio * m;
  double extra = 0.0;
  switch (p.profile) {
    case PayloadProfile::kNone: break;
    case PayloadProfile::kStep:
      if (t >= p.onset_s) extra = added;
      break;
    case PayloadProfile::kSine:
      if (t >= p.onset_s) {
        // Written as (35), 2m + m sin(2 pi t / 8) with the paper's ratios, so its digits stay.
        constexpr double kTwoPi = 6.283185307179586;
        const double total = m * (1.0 + p.sine_mean_ratio) +
                             m * p.sine_amplitude_ratio * std::sin(kTwoPi / p.sine_period_s * t);
        return total > 0.0 ? total : 0.0;
      }
      break;
    case PayloadProfile::kRamp:
      if (t >= p.onset_s + p.ramp_s) {
        extra = added;
      } else if (t > p.onset_s) {
        extra = added * (t - p.onset_s) / p.ramp_s;
      }
      break;
    case PayloadProfile::kDrop:
      if (t < p.drop_s) extra = added;
      break;
    case PayloadProfile::kBreakpoints:
      extra = interpolate_breakpoints(p.breakpoints, p.breakpoint_count, &MassBreakpoint::added_kg, t);
      break;
  }
  const double total = m + extra;
  return total > 0.0 ? total : 0.0;
}

}  // namespace windhover::sitl
