#include "firmware/estimation/disturbance_observer.hpp"

#include <cmath>

#include "firmware/math/elementary.hpp"

namespace windhover::estimation {

namespace {
constexpr Real kPoleFactor = Real(5.0);      ///< observer bandwidth / fastest loop pole
constexpr Real kRateFraction = Real(0.1);    ///< ... at most this fraction of 2 pi / Ts
constexpr Real kTwoPi = Real(6.283185307179586);
/// 1 + rho below this (the vehicle responds to thrust at less than a hundredth of its nominal
/// rate): no mass follows from it, the estimate is held.
constexpr Real kMinGainRatio = Real(0.01);

bool finite(Real x) noexcept { return std::isfinite(x); }

/// One observer update; false (state back to the prior) if it is not finite.
bool observe(Real& d_hat, Real gain, Real d, BaselineChannelCounters& c) noexcept {
  d_hat += gain * (d - d_hat);
  if (finite(d_hat)) return true;
  d_hat = Real(0.0);
  ++c.resets_non_finite;
  return false;
}
}  // namespace

Real dob_bandwidth_rule_radps(Real kp, Real kd, Real ts_s) noexcept {
  if (!(kp > Real(0.0)) || !(kd >= Real(0.0)) || !(ts_s > Real(0.0))) return Real(0.0);
  const Real disc = kd * kd - Real(4.0) * kp;
  const Real fastest = disc >= Real(0.0) ? Real(0.5) * (kd + std::sqrt(disc)) : std::sqrt(kp);
  const Real cap = kRateFraction * kTwoPi / ts_s;
  const Real w = kPoleFactor * fastest;
  return w < cap ? w : cap;
}

void DisturbanceObserver::configure(const BankConfig& bank, const DobConfig& cfg) noexcept {
  output_.configure(bank);
  for (std::size_t i = 0; i < 3; ++i) {
    const Real a = Real(1.0) - math::exp(-cfg.bandwidth_radps[i] * cfg.ts_s);
    // A bandwidth or period that is not a positive number leaves the axis at its prior.
    gain_[i] = finite(a) && a > Real(0.0) ? (a < Real(1.0) ? a : Real(1.0)) : Real(0.0);
  }
  d_ = {};
}

BaselineEstimates DisturbanceObserver::hold() noexcept { return output_.hold(); }

BaselineEstimates DisturbanceObserver::step(const PeriodData& p) noexcept {
  const BaselineLimits& lim = output_.limits();
  const ModelLimits& m = lim.model;
  // Z: the residual of the nominal model relative to the nominal specific force of the
  // period's thrust; the sample gate is the neural mass target's (which also makes the thrust
  // and the specific force positive).
  output_.mass(mass_target(p, m), [&](BaselineChannelCounters& c) {
    const Real thrust = m.thrust_coeff * p.u1_rad2ps2 * mean_cos_tilt(p);  // b u1 c [N]
    const Real nominal_sf = thrust / lim.nominal_mass_kg;                   // [m/s^2]
    const Real residual = p.acc_mps2[2] + m.gravity_mps2 - nominal_sf;     // d_z [m/s^2]
    if (!observe(d_[2], gain_[2], residual / nominal_sf, c)) return lim.nominal_mass_kg;
    const math::Guarded<Real> mass = math::safe_div(
        lim.nominal_mass_kg, Real(1.0) + d_[2], output_.estimates().mass_kg, kMinGainRatio);
    c.projected += mass.intervened ? 1u : 0u;
    return mass.value;
  });
  // X and Y: the residuals are the targets (22), (23) themselves.
  const auto observer = [this](std::size_t i) {
    return [this, i](Real target, BaselineChannelCounters& c) {
      (void)observe(d_[i], gain_[i], target, c);
      return d_[i];
    };
  };
  output_.dist<0>(dist_x_target(p, m), observer(0));
  output_.dist<1>(dist_y_target(p, m), observer(1));
  return output_.estimates();
}

}  // namespace windhover::estimation
