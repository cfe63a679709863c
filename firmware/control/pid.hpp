// Discrete PID (paper, Table 2 gains), Ts fixed, with a derivative that does not amplify
// sensor noise (docs/model.md, "PID discretisation").
//
// The D term acts on the rate of the error, measured rather than differenced: the caller
// passes the reference's rate (a noise-free quantity: the trajectory's, or a filtered
// derivative of an inner loop's setpoint, ReferenceRate below) minus the measured rate of the
// controlled variable (the velocity for a position loop, the rate for an attitude loop):
//   u_k = Kp e_k + I_k + Kd (r'_k - y'_k),   I_{k+1} = I_k + Ki Ts e_k,   I_0 = 0.
// Differencing the measured variable instead (the backward difference Kd (e_k - e_{k-1}) / Ts
// the loop used before) turns white noise of sigma into D-term noise of Kd sqrt(2) sigma / Ts.
#pragma once

#include "firmware/math/real.hpp"

namespace windhover::control {

struct PidGains {
  Real kp = 0.0;
  Real kd = 0.0;
  Real ki = 0.0;
};

class Pid {
 public:
  constexpr Pid() = default;
  constexpr Pid(PidGains gains, Real ts_s) : gains_(gains), ts_s_(ts_s) {}

  /// One sample of error e [units of the controlled variable] and its rate de/dt [units/s];
  /// returns the command. integrate = false holds the integrator (a tick whose error is
  /// predicted, not measured).
  constexpr Real update(Real error, Real error_rate, bool integrate = true) noexcept {
    const Real out = gains_.kp * error + integral_ + gains_.kd * error_rate;
    if (integrate) integral_ += gains_.ki * ts_s_ * error;
    return out;
  }

  constexpr void reset() noexcept { integral_ = 0.0; }

  /// Adds delta to the integrator (a bumpless hand-over to another feed-forward).
  constexpr void shift_integral(Real delta) noexcept { integral_ += delta; }

  [[nodiscard]] constexpr Real integral() const noexcept { return integral_; }
  [[nodiscard]] constexpr const PidGains& gains() const noexcept { return gains_; }

 private:
  PidGains gains_{};
  Real ts_s_ = Real(0.01);
  Real integral_ = 0.0;
};

/// The rate of a reference signal r, as Simulink's filtered derivative N s / (s + N)
/// discretised by backward Euler (stable for every N Ts, unlike the forward-Euler form beyond
/// N Ts = 2):  d_k = (d_{k-1} + N (r_k - r_{k-1})) / (1 + N Ts).
/// n_radps = 0 means no filter, the backward difference (r_k - r_{k-1}) / Ts (the limit of
/// N -> infinity): for a reference that is noise-free by construction (the trajectory).
/// The first sample primes r_{-1} = r_0 (no kick from the initial reference).
class ReferenceRate {
 public:
  constexpr ReferenceRate() = default;
  constexpr ReferenceRate(Real n_radps, Real ts_s) : n_radps_(n_radps), ts_s_(ts_s) {}

  /// One sample of the reference r; returns its rate [units/s].
  constexpr Real update(Real r) noexcept { return update_delta(r, r - previous_); }
  /// The same with r_k - r_{k-1} given by the caller (e.g. wrapped to +-pi for an angle).
  constexpr Real update_delta(Real r, Real delta) noexcept {
    if (!primed_) delta = Real(0.0);
    rate_ = n_radps_ > Real(0.0) ? (rate_ + n_radps_ * delta) / (Real(1.0) + n_radps_ * ts_s_)
                                 : delta / ts_s_;
    previous_ = r;
    primed_ = true;
    return rate_;
  }
  constexpr void reset() noexcept {
    previous_ = 0.0;
    rate_ = 0.0;
    primed_ = false;
  }
  [[nodiscard]] constexpr Real rate() const noexcept { return rate_; }

 private:
  Real n_radps_ = 0.0;
  Real ts_s_ = Real(0.01);
  Real previous_ = 0.0;
  Real rate_ = 0.0;
  bool primed_ = false;
};

/// Table 2 of the paper, and the filter of the attitude setpoints' rates (not in the paper).
struct CascadeGains {
  PidGains x{Real(8.0), Real(8.0), Real(0.0)};
  PidGains y{Real(8.0), Real(8.0), Real(0.0)};
  PidGains z{Real(2.0), Real(2.0), Real(0.9)};
  PidGains roll{Real(8.0), Real(8.0), Real(0.0)};
  PidGains pitch{Real(8.0), Real(8.0), Real(0.0)};
  PidGains yaw{Real(8.0), Real(8.0), Real(0.0)};
  /// N of the attitude setpoints' filtered derivative [rad/s] (ReferenceRate; 0 = unfiltered).
  Real attitude_ref_rate_n_radps = Real(0.0);
};

}  // namespace windhover::control
