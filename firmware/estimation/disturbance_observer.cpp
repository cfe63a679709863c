#include "firmware/estimation/disturbance_observer.hpp"

#include <cmath>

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
  lim_ = baseline_limits(bank);
  for (std::size_t i = 0; i < 3; ++i) {
    const Real a = Real(1.0) - std::exp(-cfg.bandwidth_radps[i] * cfg.ts_s);
    // A bandwidth or period that is not a positive number leaves the axis at its prior.
    gain_[i] = finite(a) && a > Real(0.0) ? (a < Real(1.0) ? a : Real(1.0)) : Real(0.0);
  }
  d_ = {};
  out_ = {lim_.nominal_mass_kg, Real(0.0), Real(0.0)};
  cnt_ = BaselineCounters{};
}

BaselineEstimates DisturbanceObserver::hold() noexcept {
  ++cnt_.held_ticks;
  return out_;
}

BaselineEstimates DisturbanceObserver::step(const PeriodData& p) noexcept {
  const ModelLimits& m = lim_.model;
  // Z: the residual of the nominal model relative to the nominal specific force of the
  // period's thrust; the sample gate is the neural mass target's (which also makes the thrust
  // and the specific force positive).
  if (count_sample(mass_target(p, m), cnt_.mass)) {
    const Real thrust = m.thrust_coeff * p.u1_rad2ps2 * mean_cos_tilt(p);  // b u1 c [N]
    const Real nominal_sf = thrust / lim_.nominal_mass_kg;                  // [m/s^2]
    const Real residual = p.acc_mps2[2] + m.gravity_mps2 - nominal_sf;     // d_z [m/s^2]
    if (observe(d_[2], gain_[2], residual / nominal_sf, cnt_.mass)) {
      const math::Guarded<Real> mass =
          math::safe_div(lim_.nominal_mass_kg, Real(1.0) + d_[2], out_.mass_kg, kMinGainRatio);
      cnt_.mass.projected += mass.intervened ? 1u : 0u;
      out_.mass_kg = protect(mass.value, out_.mass_kg, lim_.mass_step_kg, lim_.mass_min_kg,
                             lim_.mass_max_kg, cnt_.mass);
    } else {
      out_.mass_kg = protect(lim_.nominal_mass_kg, out_.mass_kg, lim_.mass_step_kg,
                             lim_.mass_min_kg, lim_.mass_max_kg, cnt_.mass);
    }
  }
  // X and Y: the residuals are the targets (22), (23) themselves.
  const Target tx = dist_x_target(p, m);
  if (count_sample(tx, cnt_.dist_x)) {
    (void)observe(d_[0], gain_[0], tx.value, cnt_.dist_x);
    out_.dist_x_mps2 = protect(d_[0], out_.dist_x_mps2, lim_.dist_step_mps2, -lim_.dist_max_mps2,
                               lim_.dist_max_mps2, cnt_.dist_x);
  }
  const Target ty = dist_y_target(p, m);
  if (count_sample(ty, cnt_.dist_y)) {
    (void)observe(d_[1], gain_[1], ty.value, cnt_.dist_y);
    out_.dist_y_mps2 = protect(d_[1], out_.dist_y_mps2, lim_.dist_step_mps2, -lim_.dist_max_mps2,
                               lim_.dist_max_mps2, cnt_.dist_y);
  }
  return out_;
}

}  // namespace windhover::estimation
