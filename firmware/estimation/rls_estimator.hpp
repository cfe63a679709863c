// The recursive-least-squares baseline (`--estimator rls`): scalar RLS with exponential
// forgetting on the parameter models (21)-(23) the neural estimators learn from
// (parameter_models.hpp), gated by the same validity rules, feeding the same inputs of
// (18)-(20) (the mass, dist_x, dist_y).
//
//   mass, from (33) / (21):  Zdd + g = (b u1 c) theta,  theta = 1 / m   (regressor b u1 c [N])
//       the noisy acceleration is the output, the exactly known thrust the regressor, so the
//       estimate of theta is unbiased under acceleration noise; m = 1 / theta;
//   X (22):  -s_x b u1 / m_est - Xdd = dist_x · 1
//   Y (23):   sin(phi) b u1 / m_est - Ydd = dist_y · 1
//       (a constant regressor: RLS with forgetting is then the exponentially weighted mean of
//       the targets, with a start-up gain that begins at about 1 and settles at 1 - lambda).
//
// Per parameter: e = y - phi theta; k = P phi / (lambda + phi^2 P); theta += k e;
// P = (1 - k phi) P / lambda.
// Settings, each from a stated rule (RlsConfig): forgetting lambda = 1 - 1/N with N the
// neural estimator's online window (mass 4, wind 8 samples), so that both learn from the
// same amount of recent data; initial covariance P0 = the square of the span of the
// plausible parameter (theta: 1/m_min - 1/m_max; dist: 2 dist_max), which makes the first
// sample's gain close to 1 (the prior is forgotten at once).
//
// Protection (counted): P is kept in [P0 1e-12, P0] (no covariance wind-up when the
// excitation fades); theta is projected onto its plausible range; a non-finite theta or P
// goes back to the prior; the estimates pass the same rate limit and bounds as the neural
// ones; a dropped sample or a tick without period data holds. Fixed size, no heap, no
// exceptions; a constant amount of work per tick.
#pragma once

#include "firmware/estimation/baseline_common.hpp"

namespace windhover::estimation {

/// lambda = 1 - 1 / memory_samples (the effective memory of exponential forgetting).
constexpr Real forgetting_for_memory(int memory_samples) noexcept {
  return memory_samples >= 1 ? Real(1.0) - Real(1.0) / static_cast<Real>(memory_samples) : Real(1.0);
}

struct RlsConfig {
  Real lambda_mass = forgetting_for_memory(kMassWindow);  ///< 0.75
  Real lambda_dist = forgetting_for_memory(kDistWindow);  ///< 0.875
};

/// One scalar RLS parameter with forgetting, its covariance bounded and its value projected.
class ScalarRls {
 public:
  void configure(Real prior, Real p0, Real lo, Real hi, Real lambda) noexcept;
  /// One sample y = phi theta; false if the state had to go back to the prior (non-finite).
  bool update(Real phi, Real y, BaselineChannelCounters& c) noexcept;
  [[nodiscard]] Real value() const noexcept { return theta_; }
  [[nodiscard]] Real covariance() const noexcept { return p_; }
  [[nodiscard]] Real forgetting() const noexcept { return lambda_; }

 private:
  void restart() noexcept {
    theta_ = prior_;
    p_ = p0_;
  }
  Real prior_ = 0.0, p0_ = 0.0, lo_ = 0.0, hi_ = 0.0, lambda_ = 1.0;
  Real theta_ = 0.0, p_ = 0.0;
};

class RlsEstimator {
 public:
  void configure(const BankConfig& bank, const RlsConfig& cfg) noexcept;

  BaselineEstimates step(const PeriodData& period) noexcept;
  BaselineEstimates hold() noexcept;

  [[nodiscard]] const BaselineCounters& counters() const noexcept { return output_.counters(); }
  [[nodiscard]] const ScalarRls& inverse_mass() const noexcept { return inv_mass_; }
  [[nodiscard]] const ScalarRls& dist_x() const noexcept { return dist_x_; }
  [[nodiscard]] const ScalarRls& dist_y() const noexcept { return dist_y_; }

 private:
  BaselineOutput output_{};
  ScalarRls inv_mass_{};
  ScalarRls dist_x_{};
  ScalarRls dist_y_{};
};

}  // namespace windhover::estimation
