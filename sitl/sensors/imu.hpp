// The IMU model: gyroscope and accelerometer sampled at every step of the plant's integrator
// (1 kHz) and integrated over the control period into a delta-angle and a delta-velocity.
//
// Sample j of the period (step h, attitude R_j -> R_{j+1}, velocity v_j -> v_{j+1}):
//   true rate         w_j = log(R_j^T R_{j+1}) / h                     (mean body rate of the step)
//   true specific f.  f_j = R_m^T (v_{j+1} - v_j - g h) / h,  R_m = R_j exp(h w_j / 2)
//   measured          w~ = (1 + s_g) w + b_g + n_g,   f~ = (1 + s_a) f + b_a + n_a
// n white of sigma density / sqrt(h), b a random walk started at a turn-on draw, s a fixed
// scale error per axis. Over the period, Q = prod exp(h w~_j) and
//   delta_angle = log(Q),   delta_velocity = sum Q_m,j f~_j h  (Q_m,j the rotation to mid-step j),
// both in the body frame at the start of the period. Without errors the deltas are the
// integrated truth's own: R_{k+1} = R_k exp(delta_angle), v_{k+1} = v_k + R_k delta_velocity + g T.
#pragma once

#include <array>
#include <cstdint>

#include "sitl/rigid_body.hpp"
#include "sitl/sensors/noise_process.hpp"
#include "sitl/sensors/rotation.hpp"
#include "sitl/sensors/sensor_output.hpp"
#include "sitl/sensors/sensor_faults.hpp"
#include "sitl/sensors/sensor_params.hpp"

namespace windhover::sitl {

class ImuModel {
 public:
  ImuModel(const ImuParams& params, std::uint64_t seed, double step_s) noexcept;

  void begin_period() noexcept;
  /// One integrator step of h = step_s from x0 to x1.
  void sample_step(const State& x0, const State& x1) noexcept;
  /// The faults of the next steps (sensor_faults.hpp): bias jumps added to the measured values,
  /// stuck gyro axes holding the rate of the last step before they stuck.
  void set_faults(const ImuFaultState& faults) noexcept { fault_ = faults; }
  /// The period's integrals (t_end_s: the end of the interval).
  [[nodiscard]] ImuSample end_period(double t_end_s) const noexcept;

  /// The last step's measured rate and specific force, and the biases (tests).
  [[nodiscard]] const Vec3& last_rate_radps() const noexcept { return rate_; }
  [[nodiscard]] const Vec3& last_specific_force_mps2() const noexcept { return force_; }
  [[nodiscard]] Vec3 gyro_bias_radps() const noexcept;
  [[nodiscard]] Vec3 accel_bias_mps2() const noexcept;

 private:
  ImuParams p_;
  double h_;
  double gyro_sigma_, accel_sigma_;
  GaussianNoise rng_;
  std::array<RandomWalk, 3> gyro_bias_;
  std::array<RandomWalk, 3> accel_bias_;
  Mat3 q_ = identity3();  ///< rotation since the start of the period (measured)
  Vec3 dv_{};
  double interval_s_ = 0.0;
  Vec3 rate_{}, force_{};
  ImuFaultState fault_{};
};

}  // namespace windhover::sitl
