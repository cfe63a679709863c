#include "firmware/estimation/rls_estimator.hpp"

#include <cmath>

namespace windhover::estimation {

namespace {
constexpr Real kCovarianceFloor = Real(1e-12);  ///< P_min = P0 * this
}  // namespace

void ScalarRls::configure(Real prior, Real p0, Real lo, Real hi, Real lambda) noexcept {
  prior_ = prior;
  p0_ = p0;
  lo_ = lo;
  hi_ = hi;
  lambda_ = lambda > Real(0.0) && lambda <= Real(1.0) ? lambda : Real(1.0);
  restart();
}

bool ScalarRls::update(Real phi, Real y, BaselineChannelCounters& c) noexcept {
  const Real e = y - phi * theta_;
  const Real den = lambda_ + phi * phi * p_;
  const Real k = p_ * phi / den;
  Real theta = theta_ + k * e;
  Real p = (Real(1.0) - k * phi) * p_ / lambda_;
  if (!std::isfinite(theta) || !std::isfinite(p)) {
    ++c.resets_non_finite;
    restart();
    return false;
  }
  const math::Guarded<Real> t = math::clamp(theta, lo_, hi_);
  const math::Guarded<Real> pc = math::clamp(p, p0_ * kCovarianceFloor, p0_);
  c.projected += t.intervened || pc.intervened ? 1u : 0u;
  theta_ = t.value;
  p_ = pc.value;
  return true;
}

void RlsEstimator::configure(const BankConfig& bank, const RlsConfig& cfg) noexcept {
  output_.configure(bank);
  const BaselineLimits& lim = output_.limits();
  const Real inv_lo = Real(1.0) / lim.mass_max_kg;
  const Real inv_hi = Real(1.0) / lim.mass_min_kg;
  const Real inv_span = inv_hi - inv_lo;
  inv_mass_.configure(Real(1.0) / lim.nominal_mass_kg, inv_span * inv_span, inv_lo, inv_hi,
                      cfg.lambda_mass);
  const Real d_span = Real(2.0) * lim.dist_max_mps2;
  dist_x_.configure(Real(0.0), d_span * d_span, -lim.dist_max_mps2, lim.dist_max_mps2,
                    cfg.lambda_dist);
  dist_y_.configure(Real(0.0), d_span * d_span, -lim.dist_max_mps2, lim.dist_max_mps2,
                    cfg.lambda_dist);
}

BaselineEstimates RlsEstimator::hold() noexcept { return output_.hold(); }

BaselineEstimates RlsEstimator::step(const PeriodData& p) noexcept {
  const ModelLimits& m = output_.limits().model;
  output_.mass(mass_target(p, m), [&](BaselineChannelCounters& c) {
    const Real thrust = m.thrust_coeff * p.u1_rad2ps2 * mean_cos_tilt(p);  // b u1 c [N]
    (void)inv_mass_.update(thrust, p.acc_mps2[2] + m.gravity_mps2, c);
    // theta is projected onto [1/m_max, 1/m_min], so the division is regular; guarded anyway.
    return math::safe_div(Real(1.0), inv_mass_.value(), output_.estimates().mass_kg).value;
  });
  const auto rls = [](ScalarRls& r) {
    return [&r](Real target, BaselineChannelCounters& c) {
      (void)r.update(Real(1.0), target, c);
      return r.value();
    };
  };
  output_.dist<0>(dist_x_target(p, m), rls(dist_x_));
  output_.dist<1>(dist_y_target(p, m), rls(dist_y_));
  return output_.estimates();
}

}  // namespace windhover::estimation
