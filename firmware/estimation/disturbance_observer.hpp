// The disturbance-observer baseline (`--estimator dob`): per axis, a first-order disturbance
// observer that estimates the lumped disturbance acceleration from the commanded thrust, the
// attitude and the measured acceleration, and feeds the inputs of (18)-(20) the neural
// estimators feed (the mass through the Z channel, dist_x and dist_y).
//
// Each period gives the inverse-model residual of the axis, from the same parameter models the
// neural estimators learn from (parameter_models.hpp), gated by the same validity rules:
//   Z:  d_z = (Zdd + g) - b u1 c / m_nom            (the nominal model (33); c = cos(theta) cos(phi))
//   X:  d_x = -s_x b u1 / m_est - Xdd               (22)
//   Y:  d_y =  sin(phi) b u1 / m_est - Ydd          (23)
// and the observer is the Q filter Q(s) = w / (s + w) on it, discretised exactly at Ts:
//   d_hat <- d_hat + a (d - d_hat),  a = 1 - exp(-w Ts).
// On Z the filtered quantity is d_z relative to the nominal specific force of the period's
// thrust, rho = d_z / (b u1 c / m_nom): a payload scales the vehicle's response to thrust, so
// rho = m_nom / m - 1 whatever thrust the controller commands, and the observer's loop does not
// run through the controller's response to its own estimate (filtering d_z itself and
// converting at the current thrust can limit-cycle once the thrust follows the estimate;
// DisturbanceObserver.ReadsATripledMassThroughTheZChannel flies that loop and settles). The estimate reaches (18) as the mass m = m_nom / (1 + rho_hat)
// (the true mass for a payload; for a vertical wind the virtual mass the neural mass
// estimator also reads).
//
// The bandwidth w is chosen once per axis by a rule (dob_bandwidth_rule_radps), not per table:
// five times the fastest closed-loop pole of the axis's PD position loop (so the observer
// settles before the loop reacts), at most a tenth of the sampling rate 2 pi / Ts.
//
// Protection (counted): the estimates pass the same rate limit and bounds as the neural ones;
// a dropped sample (singular, implausible, non-finite) holds the estimate; a non-finite
// observer state goes back to the prior (no disturbance); a tick without period data holds.
// Fixed size, no heap, no exceptions; a constant amount of work per tick.
#pragma once

#include <array>

#include "firmware/estimation/baseline_common.hpp"

namespace windhover::estimation {

/// The observer bandwidth rule [rad/s] for an axis whose position loop is the PD
/// r = kp e + kd de/dt on a double integrator (closed loop s^2 + kd s + kp): five times the
/// magnitude of its fastest pole, at most a tenth of the sampling rate 2 pi / ts_s. Table 2's
/// kp = kd = 8 give poles 1.17 and 6.83 rad/s, so w = 34.1 rad/s (a = 0.289 at Ts = 10 ms).
Real dob_bandwidth_rule_radps(Real kp, Real kd, Real ts_s) noexcept;

struct DobConfig {
  std::array<Real, 3> bandwidth_radps{};  ///< per axis x, y, z (dob_bandwidth_rule_radps)
  Real ts_s = 0.0;                        ///< control period
};

class DisturbanceObserver {
 public:
  void configure(const BankConfig& bank, const DobConfig& cfg) noexcept;

  /// One tick with the data of the period that just ended: update the observers, return the
  /// estimates for this tick.
  BaselineEstimates step(const PeriodData& period) noexcept;
  /// A tick without period data: the estimates are held.
  BaselineEstimates hold() noexcept;

  [[nodiscard]] const BaselineCounters& counters() const noexcept { return output_.counters(); }
  /// The observer gain a of an axis (0 x, 1 y, 2 z).
  [[nodiscard]] Real gain(int axis) const noexcept { return gain_[static_cast<std::size_t>(axis)]; }
  /// The observer state of an axis: X, Y the disturbance acceleration [m/s^2]; Z rho, the
  /// disturbance relative to the nominal specific force [1].
  [[nodiscard]] Real disturbance_mps2(int axis) const noexcept { return d_[static_cast<std::size_t>(axis)]; }

 private:
  BaselineOutput output_{};
  std::array<Real, 3> gain_{};
  std::array<Real, 3> d_{};
};

}  // namespace windhover::estimation
