#include "sitl/wind_profile.hpp"

#include <cmath>

#include "sitl/breakpoints.hpp"

namespace windhover::sitl {

std::uint64_t GaussianNoise::next_u64() noexcept {
  // splitmix64 (Steele, Lea, Flood 2014): full period 2^64, passes BigCrush.
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double GaussianNoise::next() noexcept {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  // Two uniforms in (0, 1]: 53 random bits each, never 0 so log() is finite.
  const double u1 = (static_cast<double>(next_u64() >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = (static_cast<double>(next_u64() >> 11) + 1.0) * 0x1.0p-53;
  const double r = std::sqrt(-2.0 * std::log(u1));
  constexpr double kTwoPi = 6.283185307179586;
  spare_ = r * std::sin(kTwoPi * u2);
  have_spare_ = true;
  return r * std::cos(kTwoPi * u2);
}

PaperWind::PaperWind(const WindParams& params) noexcept
    : p_(params),
      noise_(params.seed),
      // SNR = mean^2 / sigma^2 = 10^(dB/10); the mean is the profile's mean speed at 20 m.
      sigma_mps_(std::isfinite(params.noise_sigma_mps)
                     ? params.noise_sigma_mps
                     : params.v20_mps / std::sqrt(std::pow(10.0, params.snr_db / 10.0))) {}

double PaperWind::mean_v20_mps(double t) const noexcept {
  if (p_.profile == WindProfile::kGusts) {
    double v = p_.steady_mps;
    constexpr double kTwoPi = 6.283185307179586;
    for (std::size_t i = 0; i < p_.gust_count && i < kMaxGusts; ++i) {
      const Gust& g = p_.gusts[i];
      if (t >= g.start_s && t < g.start_s + g.duration_s) {
        v += 0.5 * g.amplitude_mps * (1.0 - std::cos(kTwoPi * (t - g.start_s) / g.duration_s));
      }
    }
    return v;
  }
  if (p_.profile == WindProfile::kBreakpoints) {
    return interpolate_breakpoints(p_.breakpoints, p_.breakpoint_count, &WindBreakpoint::v20_mps, t);
  }
  if (p_.profile == WindProfile::kNone || t < p_.onset_s) return 0.0;
  if (p_.profile == WindProfile::kStep) return p_.v20_mps;
  constexpr double kTwoPi = 6.283185307179586;
  return p_.v20_mps + p_.sine_amplitude_mps * std::sin(kTwoPi / p_.sine_period_s * t);
}

void PaperWind::begin_period(double t) noexcept {
  // One draw per period whether or not the wind blows yet, so the noise sequence after the
  // onset does not depend on the onset time.
  const double n = noise_.next();
  const double mean = mean_v20_mps(t);
  v20_now_ = (mean == 0.0 || !p_.noise) ? mean : mean + sigma_mps_ * n;
}

double PaperWind::speed_at_mps(double z_m) const noexcept {
  if (z_m <= p_.log_c) return 0.0;
  return v20_now_ * std::log(z_m / p_.log_c) / std::log(20.0 / p_.log_c);
}

std::array<double, 3> PaperWind::disturbance_mps2(double, const State& x,
                                                  double mass_kg) const noexcept {
  const double vw = speed_at_mps(x.pos_m[2]);
  if (vw == 0.0 || !(mass_kg > 0.0)) return {};
  const double sgn = vw > 0.0 ? 1.0 : -1.0;
  const double k = sgn * p_.rho_air_kgpm3 * p_.cd / (2.0 * mass_kg);
  const double rx = x.vel_mps[0] - 2.0 * vw;  // (41)
  const double ry = x.vel_mps[1] - 2.0 * vw;  // (42)
  const double rz = x.vel_mps[2] - vw;        // (43)
  return {k * p_.area_m2[0] * rx * rx, k * p_.area_m2[1] * ry * ry, k * p_.area_m2[2] * rz * rz};
}

}  // namespace windhover::sitl
