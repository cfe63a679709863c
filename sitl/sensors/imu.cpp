#include "sitl/sensors/imu.hpp"

namespace windhover::sitl {

namespace {
std::array<RandomWalk, 3> walks(double density, double step_s, double turn_on, GaussianNoise& rng) noexcept {
  const double b0 = turn_on * rng.next();
  const double b1 = turn_on * rng.next();
  const double b2 = turn_on * rng.next();
  return {RandomWalk(density, step_s, b0), RandomWalk(density, step_s, b1), RandomWalk(density, step_s, b2)};
}
}  // namespace

ImuModel::ImuModel(const ImuParams& p, std::uint64_t seed, double step_s) noexcept
    : p_(p),
      h_(step_s),
      gyro_sigma_(white_sigma(p.gyro_noise_density_radps_rthz, step_s)),
      accel_sigma_(white_sigma(p.accel_noise_density_mps2_rthz, step_s)),
      rng_(seed),
      gyro_bias_(walks(p.gyro_random_walk_radps2_rthz, step_s, p.gyro_turn_on_bias_radps, rng_)),
      accel_bias_(walks(p.accel_random_walk_mps3_rthz, step_s, p.accel_turn_on_bias_mps2, rng_)) {}

void ImuModel::begin_period() noexcept {
  q_ = identity3();
  dv_ = {};
  interval_s_ = 0.0;
}

void ImuModel::sample_step(const State& x0, const State& x1) noexcept {
  const Mat3 r0 = attitude_dcm(x0.att_rad);
  const Mat3 r1 = attitude_dcm(x1.att_rad);
  const Vec3 rot = log_so3(mul(transpose(r0), r1));
  Vec3 half{};
  for (std::size_t i = 0; i < 3; ++i) half[i] = 0.5 * rot[i];
  const Mat3 r_mid = mul(r0, exp_so3(half));
  Vec3 impulse{};  // v1 - v0 - g h, world frame
  for (std::size_t i = 0; i < 3; ++i) impulse[i] = x1.vel_mps[i] - x0.vel_mps[i];
  impulse[2] += kGravity_mps2 * h_;
  const Vec3 f_body = mul(transpose(r_mid), impulse);

  Vec3 theta{};
  for (std::size_t i = 0; i < 3; ++i) {
    const double w = rot[i] / h_;
    const double f = f_body[i] / h_;
    const double w_meas = (1.0 + p_.gyro_scale_error[i]) * w + gyro_bias_[i].value() + gyro_sigma_ * rng_.next();
    const double f_meas = (1.0 + p_.accel_scale_error[i]) * f + accel_bias_[i].value() + accel_sigma_ * rng_.next();
    if (fault_.any) {
      // The noise is drawn as without the fault: the streams stay those of the fault-free flight.
      if (!fault_.gyro_stuck[i]) rate_[i] = w_meas + fault_.gyro_offset_radps[i];
      force_[i] = f_meas + fault_.accel_offset_mps2[i];
    } else {
      rate_[i] = w_meas;
      force_[i] = f_meas;
    }
    theta[i] = rate_[i] * h_;
    half[i] = 0.5 * theta[i];
  }
  const Vec3 df = mul(mul(q_, exp_so3(half)), force_);
  for (std::size_t i = 0; i < 3; ++i) dv_[i] += df[i] * h_;
  q_ = mul(q_, exp_so3(theta));
  interval_s_ += h_;
  for (std::size_t i = 0; i < 3; ++i) {
    gyro_bias_[i].step(rng_);
    accel_bias_[i].step(rng_);
  }
}

ImuSample ImuModel::end_period(double t_end_s) const noexcept {
  ImuSample s;
  s.fresh = true;
  s.t_valid_s = t_end_s;
  s.interval_s = interval_s_;
  s.delta_angle_rad = log_so3(q_);
  s.delta_velocity_mps = dv_;
  return s;
}

Vec3 ImuModel::gyro_bias_radps() const noexcept {
  return {gyro_bias_[0].value(), gyro_bias_[1].value(), gyro_bias_[2].value()};
}
Vec3 ImuModel::accel_bias_mps2() const noexcept {
  return {accel_bias_[0].value(), accel_bias_[1].value(), accel_bias_[2].value()};
}

}  // namespace windhover::sitl
