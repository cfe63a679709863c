// Discrete PID (paper, Table 2 gains), Ts fixed.
//
// Discretisation (docs/model.md, "PID discretisation"): the one of a discrete parallel PID with a forward-Euler
// integrator and a forward-Euler derivative filter of coefficient N = 1/Ts, which reduces the
// filtered derivative exactly to a backward difference:
//   u_k = Kp e_k + I_k + Kd (e_k - e_{k-1}) / Ts,   I_{k+1} = I_k + Ki Ts e_k,   I_0 = 0.
// The first sample primes e_{-1} = e_0, so a non-zero initial error gives no derivative kick.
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

  /// One sample of error e [units of the controlled variable]; returns the command.
  /// integrate = false holds the integrator (a tick whose error is predicted, not measured).
  constexpr Real update(Real error, bool integrate = true) noexcept {
    if (!primed_) {
      previous_error_ = error;
      primed_ = true;
    }
    const Real out = gains_.kp * error + integral_ +
                       gains_.kd * (error - previous_error_) / ts_s_;
    if (integrate) integral_ += gains_.ki * ts_s_ * error;
    previous_error_ = error;
    return out;
  }

  /// Replaces the error memory the derivative uses (e.g. rebuilt from a measured rate after a
  /// tick without data); the integrator is untouched.
  constexpr void set_previous_error(Real error) noexcept {
    previous_error_ = error;
    primed_ = true;
  }
  constexpr void reset() noexcept {
    integral_ = 0.0;
    previous_error_ = 0.0;
    primed_ = false;
  }

  /// Adds delta to the integrator (a bumpless hand-over to another feed-forward).
  constexpr void shift_integral(Real delta) noexcept { integral_ += delta; }

  [[nodiscard]] constexpr Real integral() const noexcept { return integral_; }
  [[nodiscard]] constexpr const PidGains& gains() const noexcept { return gains_; }

 private:
  PidGains gains_{};
  Real ts_s_ = Real(0.01);
  Real integral_ = 0.0;
  Real previous_error_ = 0.0;
  bool primed_ = false;
};

/// Table 2 of the paper.
struct CascadeGains {
  PidGains x{Real(8.0), Real(8.0), Real(0.0)};
  PidGains y{Real(8.0), Real(8.0), Real(0.0)};
  PidGains z{Real(2.0), Real(2.0), Real(0.9)};
  PidGains roll{Real(8.0), Real(8.0), Real(0.0)};
  PidGains pitch{Real(8.0), Real(8.0), Real(0.0)};
  PidGains yaw{Real(8.0), Real(8.0), Real(0.0)};
};

}  // namespace windhover::control
