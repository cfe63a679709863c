#include "firmware/nav/ekf.hpp"

#include <cmath>

namespace windhover::nav {

namespace {

bool finite(Real x) noexcept { return math::detail::is_finite(x); }
bool finite(const Vec3& v) noexcept { return finite(v[0]) && finite(v[1]) && finite(v[2]); }
bool finite(const Quat& q) noexcept {
  return finite(q[0]) && finite(q[1]) && finite(q[2]) && finite(q[3]);
}
bool positive(Real x) noexcept { return x > Real(0) && finite(x); }

/// The bias-corrected increments of one IMU interval.
struct Increments {
  Vec3 dangle_rad;
  Vec3 dvel_mps;
};

Increments corrected(const Nominal& x, const ImuDelta& imu) noexcept {
  return {sub(imu.dangle_rad, scale(x.gyro_bias_radps, imu.dt_s)),
          sub(imu.dvel_mps, scale(x.accel_bias_mps2, imu.dt_s))};
}

/// The nominal state over one IMU interval. The IMU's integrals are those of DroneCAN RawIMU as
/// the plant's IMU delivers them (docs/model.md "IMU"): the delta angle is the rotation vector of
/// the interval and the delta velocity the specific force integrated in the body frame at the
/// interval's start, so R_{k+1} = R_k exp(dtheta) and v_{k+1} = v_k + R_k dv + g dt exactly; no
/// rotation of dv within the interval is added (a raw, uncompensated integral would need
/// dtheta x dv / 2; applied to the plant's it was an error of w x f dt / 2 in acceleration,
/// docs/estimator.md "The wind step under mocap").
void advance_nominal(Nominal& x, const ImuDelta& imu, Real gravity_mps2) noexcept {
  const Increments d = corrected(x, imu);
  const Mat3 r = rotation(x.att);
  Vec3 dv_world = mul(r, d.dvel_mps);
  dv_world[2] -= gravity_mps2 * imu.dt_s;
  for (std::size_t i = 0; i < 3; ++i) {
    x.pos_m[i] += x.vel_mps[i] * imu.dt_s + Real(0.5) * dv_world[i] * imu.dt_s;
    x.vel_mps[i] += dv_world[i];
  }
  x.att = normalized(multiply(x.att, quat_exp(d.dangle_rad)));
}

using Idx = std::size_t;
constexpr Idx u(int i) noexcept { return static_cast<Idx>(i); }

}  // namespace

bool Ekf::init(const EkfConfig& config, const EkfInit& in) noexcept {
  initialised_ = false;
  const bool noise_ok =
      positive(config.gyro_noise_radps_rthz) && positive(config.accel_noise_mps2_rthz) &&
      positive(config.gyro_bias_walk_radps2_rthz) && positive(config.accel_bias_walk_mps3_rthz) &&
      positive(config.baro_bias_walk_mps_rthz) && positive(config.gravity_mps2) &&
      positive(config.gnss_pos_xy_m) && positive(config.gnss_pos_z_m) &&
      positive(config.gnss_vel_mps) && positive(config.gnss_vel_z_mps) && positive(config.mocap_pos_m) &&
      positive(config.mocap_att_rad) && positive(config.baro_m) && positive(config.mag_field) &&
      positive(config.mocap_reset_vel_sigma_mps) && finite(config.held_imu_accel_sigma_mps2) &&
      finite(config.held_imu_rate_sigma_radps) && config.held_imu_accel_sigma_mps2 >= Real(0) &&
      config.held_imu_rate_sigma_radps >= Real(0) &&
      positive(config.gnss_gate_sigma) && positive(config.mocap_gate_sigma) &&
      positive(config.baro_gate_sigma) && positive(config.mag_gate_sigma) &&
      finite(config.earth_field) && norm(config.earth_field) > Real(0) &&
      positive(config.min_variance) && positive(config.max_variance) &&
      config.min_variance < config.max_variance;
  const bool horizon_ok = config.horizon_periods >= 0 && config.horizon_periods <= kMaxHorizonPeriods;
  const bool init_ok = finite(in.att) && finite(in.vel_mps) && finite(in.pos_m) &&
                       positive(in.att_sigma_rad) && positive(in.vel_sigma_mps) &&
                       positive(in.pos_sigma_m) && positive(in.gyro_bias_sigma_radps) &&
                       positive(in.accel_bias_sigma_mps2) && positive(in.baro_bias_sigma_m);
  if (!noise_ok || !horizon_ok || !init_ok) return false;

  cfg_ = config;
  if (!cfg_.delay_compensation) cfg_.horizon_periods = 0;
  x_ = Nominal{};
  x_.att = normalized(in.att);
  x_.vel_mps = in.vel_mps;
  x_.pos_m = in.pos_m;
  for (auto& row : P_) row.fill(Real(0));
  const auto set = [this](int first, Real sigma) {
    for (int i = 0; i < 3 && first + i < kStates; ++i) P_[u(first + i)][u(first + i)] = sigma * sigma;
  };
  set(kAtt, in.att_sigma_rad);
  set(kVel, in.vel_sigma_mps);
  set(kPos, in.pos_sigma_m);
  set(kGyroBias, in.gyro_bias_sigma_radps);
  set(kAccelBias, in.accel_bias_sigma_mps2);
  P_[u(kBaroBias)][u(kBaroBias)] = in.baro_bias_sigma_m * in.baro_bias_sigma_m;

  horizon_time_us_ = now_us_ = last_position_us_ = in.time_us;
  last_imu_ = ImuDelta{in.time_us, Real(0.01), {}, {}};
  imu_.clear();
  gnss_.clear();
  mocap_.clear();
  baro_.clear();
  mag_.clear();
  counters_ = EkfCounters{};
  numerical_fault_ = false;
  variance_at_max_ = false;
  pending_reset_rad_ = Vec3{};
  update_pending_ = false;
  have_imu_ = false;
  held_run_ = 0;
  innovations_ = {};
  initialised_ = true;
  update_output();
  return true;
}

bool Ekf::predict(const ImuDelta& imu) noexcept {
  if (!predict_output(imu)) return false;
  update();
  return true;
}

bool Ekf::predict_output(const ImuDelta& imu) noexcept {
  const bool ok = initialised_ && finite(imu.dangle_rad) && finite(imu.dvel_mps) &&
                  imu.dt_s > Real(0) && imu.dt_s <= Real(0.1) && imu.time_us > now_us_;
  if (!ok) {
    ++counters_.bad_imu;
    return false;
  }
  update();  // a previous interval's, if it was not run
  now_us_ = imu.time_us;
  last_imu_ = imu;
  if (!imu.held) {
    have_imu_ = true;
    held_run_ = 0;
  }
  (void)imu_.push(imu);  // never full: one slot more than the longest horizon, popped in update()
  // The replay of the queue from the horizon ends where the previous output was, so one step
  // brings it to the present: the same arithmetic as update()'s full replay, the same bits.
  advance_nominal(out_x_, imu, cfg_.gravity_mps2);
  write_output();
  update_pending_ = true;
  return true;
}

bool Ekf::hold_imu(std::uint64_t time_us) noexcept {
  if (!initialised_ || !have_imu_ || time_us <= now_us_) return false;
  ImuDelta d = last_imu_;
  d.time_us = time_us;
  d.held = true;
  d.held_age = held_run_ + 1;
  if (!predict_output(d)) return false;
  ++held_run_;
  ++counters_.held_imu;
  if (held_run_ > counters_.longest_hold) counters_.longest_hold = held_run_;
  return true;
}

void Ekf::update() noexcept {
  if (!update_pending_) return;
  update_pending_ = false;
  while (imu_.size() > static_cast<std::size_t>(cfg_.horizon_periods)) {
    hal::enter_stage(probe_, hal::Stage::kNavPredict);
    propagate(imu_.front());
    horizon_time_us_ = imu_.front().time_us;
    imu_.pop();
  }
  if (cfg_.delay_compensation) fuse_due();
  hal::enter_stage(probe_, hal::Stage::kNavOutput);
  hygiene();
  update_output();
}

void Ekf::propagate(const ImuDelta& imu) noexcept {
  const Real dt = imu.dt_s;
  const Increments d = corrected(x_, imu);
  // The error-state transition F (docs/estimator.md): identity but for these blocks.
  const Mat3 r0 = rotation(x_.att);
  const Mat3 att_att = rotation(conjugate(quat_exp(d.dangle_rad)));  // exp(-dtheta)
  const Mat3 dv_skew = skew(d.dvel_mps);
  Mat3 vel_att{};  // -R [dv]x
  Mat3 vel_ba{};   // -R dt
  for (Idx i = 0; i < 3; ++i) {
    for (Idx j = 0; j < 3; ++j) {
      Real s = Real(0);
      for (Idx k = 0; k < 3; ++k) s += r0[i][k] * dv_skew[k][j];
      vel_att[i][j] = -s;
      vel_ba[i][j] = -r0[i][j] * dt;
    }
  }
  const Real half_dt = Real(0.5) * dt;

  // out = F in, column by column, F's structure written out (no multiplications by zero).
  const auto apply_f = [&](const Covariance& in, Covariance& out) {
    for (Idx c = 0; c < u(kStates); ++c) {
      for (Idx i = 0; i < 3; ++i) {
        Real a = -dt * in[u(kGyroBias) + i][c];
        Real v = Real(0);
        for (Idx j = 0; j < 3; ++j) {
          a += att_att[i][j] * in[u(kAtt) + j][c];
          v += vel_att[i][j] * in[u(kAtt) + j][c] + vel_ba[i][j] * in[u(kAccelBias) + j][c];
        }
        out[u(kAtt) + i][c] = a;
        out[u(kVel) + i][c] = in[u(kVel) + i][c] + v;
        out[u(kPos) + i][c] = in[u(kPos) + i][c] + dt * in[u(kVel) + i][c] + half_dt * v;
      }
      for (Idx r = u(kGyroBias); r < u(kStates); ++r) out[r][c] = in[r][c];
    }
  };
  apply_f(P_, work_a_);  // F P
  for (Idx i = 0; i < u(kStates); ++i)
    for (Idx j = 0; j < u(kStates); ++j) work_b_[i][j] = work_a_[j][i];  // (F P)^T = P F^T
  apply_f(work_b_, P_);  // F P F^T
  for (Idx i = 0; i < u(kStates); ++i)
    for (Idx j = i + 1; j < u(kStates); ++j) {
      const Real m = Real(0.5) * (P_[i][j] + P_[j][i]);
      P_[i][j] = m;
      P_[j][i] = m;
    }

  // Process noise: white rate and specific-force noise integrated over the interval, bias
  // random walks (variance density times dt).
  Real q_att = cfg_.gyro_noise_radps_rthz * cfg_.gyro_noise_radps_rthz * dt;
  Real q_vel = cfg_.accel_noise_mps2_rthz * cfg_.accel_noise_mps2_rthz * dt;
  if (imu.held) {  // the interval is a copy of the last real one: what changed since is unknown
    const auto age = static_cast<Real>(imu.held_age);
    const Real da = cfg_.held_imu_rate_sigma_radps * age * dt;
    const Real dv = cfg_.held_imu_accel_sigma_mps2 * age * dt;
    q_att += da * da;
    q_vel += dv * dv;
  }
  const Real q_bg = cfg_.gyro_bias_walk_radps2_rthz * cfg_.gyro_bias_walk_radps2_rthz * dt;
  const Real q_ba = cfg_.accel_bias_walk_mps3_rthz * cfg_.accel_bias_walk_mps3_rthz * dt;
  for (Idx i = 0; i < 3; ++i) {
    P_[u(kAtt) + i][u(kAtt) + i] += q_att;
    P_[u(kVel) + i][u(kVel) + i] += q_vel;
    P_[u(kGyroBias) + i][u(kGyroBias) + i] += q_bg;
    P_[u(kAccelBias) + i][u(kAccelBias) + i] += q_ba;
  }
  P_[u(kBaroBias)][u(kBaroBias)] +=
      cfg_.baro_bias_walk_mps_rthz * cfg_.baro_bias_walk_mps_rthz * dt;

  advance_nominal(x_, imu, cfg_.gravity_mps2);
  ++counters_.predictions;
}

Real Ekf::innovation_variance(const Row& h, Real variance) const noexcept {
  Real s = variance;
  for (int a = 0; a < h.n; ++a)
    for (int b = 0; b < h.n; ++b)
      s += h.val[u(a)] * P_[u(h.idx[u(a)])][u(h.idx[u(b)])] * h.val[u(b)];
  return s;
}

void Ekf::scalar_update(const Row& h, Real innovation, Real variance) noexcept {
  StateVector ph{};  // P H^T
  for (Idx i = 0; i < u(kStates); ++i) {
    Real s = Real(0);
    for (int a = 0; a < h.n; ++a) s += P_[i][u(h.idx[u(a)])] * h.val[u(a)];
    ph[i] = s;
  }
  Real s = variance;
  for (int a = 0; a < h.n; ++a) s += h.val[u(a)] * ph[u(h.idx[u(a)])];
  if (!positive(s)) {
    numerical_fault_ = true;
    return;
  }
  StateVector k{};
  StateVector dx{};
  for (Idx i = 0; i < u(kStates); ++i) {
    k[i] = ph[i] / s;
    dx[i] = k[i] * innovation;
  }
  // Joseph form (I - K H) P (I - K H)^T + K R K^T as two rank-one corrections: with
  // P1 = P - K (H P) = P - K ph^T and w = P1 H^T, (I - K H) P (I - K H)^T = P1 - w K^T.
  // w needs P1 only in H's columns, formed here as P1 would be; the result's symmetric part
  // P - K ph^T - (w K^T + K w^T) / 2 + R K K^T is then written in one pass over the upper
  // triangle, mirrored.
  StateVector g{};
  StateVector c{};
  for (Idx i = 0; i < u(kStates); ++i) {
    Real w = Real(0);
    for (int a = 0; a < h.n; ++a) {
      const Idx col = u(h.idx[u(a)]);
      w += (P_[i][col] - k[i] * ph[col]) * h.val[u(a)];
    }
    g[i] = ph[i] + Real(0.5) * w;
    c[i] = variance * k[i] - Real(0.5) * w;
  }
  for (Idx i = 0; i < u(kStates); ++i)
    for (Idx j = i; j < u(kStates); ++j) {
      const Real v = P_[i][j] - k[i] * g[j] + c[i] * k[j];
      P_[i][j] = v;
      P_[j][i] = v;
    }
  inject(dx);
}

void Ekf::inject(const StateVector& dx) noexcept {
  const Vec3 dtheta{dx[u(kAtt)], dx[u(kAtt) + 1], dx[u(kAtt) + 2]};
  x_.att = normalized(multiply(x_.att, quat_exp(dtheta)));
  for (Idx i = 0; i < 3; ++i) {
    x_.vel_mps[i] += dx[u(kVel) + i];
    x_.pos_m[i] += dx[u(kPos) + i];
    x_.gyro_bias_radps[i] += dx[u(kGyroBias) + i];
    x_.accel_bias_mps2[i] += dx[u(kAccelBias) + i];
  }
  x_.baro_bias_m += dx[u(kBaroBias)];
  pending_reset_rad_ = add(pending_reset_rad_, dtheta);
}

void Ekf::reset_attitude_error() noexcept {
  // After a measurement's scalar updates the attitude error is reset to zero about the
  // corrected attitude: P <- G P G^T with G = I - [dtheta / 2]x on the attitude block (the
  // other blocks are additive, G = I), dtheta the sum of the measurement's corrections (once
  // per measurement, as Crazyflie's finalize; the neglected cross terms are third order).
  const Vec3 dtheta = pending_reset_rad_;
  pending_reset_rad_ = Vec3{};
  Mat3 g = skew(scale(dtheta, Real(-0.5)));
  for (Idx i = 0; i < 3; ++i) g[i][i] += Real(1);
  for (Idx c = 0; c < u(kStates); ++c) {  // rows: G P
    Vec3 col{};
    for (Idx i = 0; i < 3; ++i)
      col[i] = g[i][0] * P_[0][c] + g[i][1] * P_[1][c] + g[i][2] * P_[2][c];
    for (Idx i = 0; i < 3; ++i) P_[i][c] = col[i];
  }
  for (Idx r = 0; r < u(kStates); ++r) {  // columns: (G P) G^T
    Vec3 row{};
    for (Idx i = 0; i < 3; ++i)
      row[i] = P_[r][0] * g[i][0] + P_[r][1] * g[i][1] + P_[r][2] * g[i][2];
    for (Idx i = 0; i < 3; ++i) P_[r][i] = row[i];
  }
}

void Ekf::hygiene() noexcept {
  variance_at_max_ = false;
  const bool state_finite = finite(x_.att) && finite(x_.vel_mps) && finite(x_.pos_m) &&
                            finite(x_.gyro_bias_radps) && finite(x_.accel_bias_mps2) &&
                            finite(x_.baro_bias_m);
  if (!state_finite) numerical_fault_ = true;
  for (Idx i = 0; i < u(kStates); ++i) {
    const Real v = P_[i][i];
    if (!finite(v)) {
      numerical_fault_ = true;
    } else if (v < cfg_.min_variance) {
      P_[i][i] = cfg_.min_variance;  // adding to the diagonal keeps P positive definite
      ++counters_.variance_clamps;
    } else if (v > cfg_.max_variance) {
      // Scaling row and column i by the same factor is a congruence: P stays positive definite.
      const Real f = std::sqrt(cfg_.max_variance / v);
      for (Idx j = 0; j < u(kStates); ++j) {
        P_[i][j] *= f;
        P_[j][i] *= f;
      }
      P_[i][i] = cfg_.max_variance;  // f * f * v, exactly
      variance_at_max_ = true;
      ++counters_.variance_clamps;
    }
  }
}

bool Ekf::admit(Sensor s, std::uint64_t time_us, bool values_finite) noexcept {
  SensorCounters& c = counters_.sensor[u(static_cast<int>(s))];
  ++c.received;
  if (!initialised_ || !values_finite) {
    ++c.rejected_input;
    return false;
  }
  if (!cfg_.delay_compensation) return true;  // fused now, its time of validity ignored
  const auto half_period_us = static_cast<std::uint64_t>(last_dt_s_ * Real(5e5));
  if (time_us > now_us_ + half_period_us) {
    ++c.rejected_input;
    return false;
  }
  if (time_us + half_period_us < horizon_time_us_) {
    ++c.rejected_late;
    ++c.consecutive_rejections;
    return false;
  }
  return true;
}

bool Ekf::gate(Sensor s, Real worst_ratio) noexcept {
  SensorCounters& c = counters_.sensor[u(static_cast<int>(s))];
  c.last_test_ratio = worst_ratio;
  if (worst_ratio <= Real(1)) {
    ++c.fused;
    c.consecutive_rejections = 0;
    return true;
  }
  ++c.rejected_gate;
  ++c.consecutive_rejections;
  return false;
}

bool Ekf::reset_due(Sensor s, std::uint32_t limit) const noexcept {
  return limit > 0 && counters_.sensor[u(static_cast<int>(s))].consecutive_rejections >= limit;
}

void Ekf::reset_state_variance(int i, Real variance) noexcept {
  for (Idx j = 0; j < u(kStates); ++j) {
    P_[u(i)][j] = Real(0);
    P_[j][u(i)] = Real(0);
  }
  P_[u(i)][u(i)] = variance;
}

void Ekf::reset_to_gnss(const GnssSample& s) noexcept {
  const std::array<Real, 3> var_pos{cfg_.gnss_pos_xy_m * cfg_.gnss_pos_xy_m,
                                    cfg_.gnss_pos_xy_m * cfg_.gnss_pos_xy_m,
                                    cfg_.gnss_pos_z_m * cfg_.gnss_pos_z_m};
  const std::array<Real, 3> var_vel{cfg_.gnss_vel_mps * cfg_.gnss_vel_mps, cfg_.gnss_vel_mps * cfg_.gnss_vel_mps,
                                    cfg_.gnss_vel_z_mps * cfg_.gnss_vel_z_mps};
  for (int i = 0; i < 3; ++i) {
    x_.pos_m[u(i)] = s.pos_m[u(i)];
    x_.vel_mps[u(i)] = s.vel_mps[u(i)];
    reset_state_variance(kPos + i, var_pos[u(i)]);
    reset_state_variance(kVel + i, var_vel[u(i)]);
  }
  SensorCounters& c = counters_.sensor[u(static_cast<int>(Sensor::gnss))];
  ++c.resets;
  c.consecutive_rejections = 0;
  last_position_us_ = s.time_us;
}

void Ekf::reset_to_mocap(const MocapSample& s, const Quat& q_meas) noexcept {
  x_.att = q_meas;
  for (int i = 0; i < 3; ++i) {
    x_.pos_m[u(i)] = s.pos_m[u(i)];
    reset_state_variance(kPos + i, cfg_.mocap_pos_m * cfg_.mocap_pos_m);
    reset_state_variance(kAtt + i, cfg_.mocap_att_rad * cfg_.mocap_att_rad);
    reset_state_variance(kVel + i, cfg_.mocap_reset_vel_sigma_mps * cfg_.mocap_reset_vel_sigma_mps);
  }
  SensorCounters& c = counters_.sensor[u(static_cast<int>(Sensor::mocap))];
  ++c.resets;
  c.consecutive_rejections = 0;
  last_position_us_ = s.time_us;
}

namespace {
template <class Queue, class Sample>
bool queue_sample(Queue& q, const Sample& s, std::uint32_t& rejected_input) noexcept {
  if (q.push(s)) return true;
  ++rejected_input;
  return false;
}
}  // namespace

bool Ekf::fuse_gnss(const GnssSample& s) noexcept {
  if (!admit(Sensor::gnss, s.time_us, finite(s.pos_m) && finite(s.vel_mps))) return false;
  if (!cfg_.delay_compensation) {
    fuse_gnss_now(s);
    finish_fusion();
    return true;
  }
  if (!queue_sample(gnss_, s, counters_.sensor[0].rejected_input)) return false;
  if (fuse_due()) finish_fusion();  // else it waits for the horizon: nothing changed yet
  return true;
}

bool Ekf::fuse_mocap(const MocapSample& s) noexcept {
  const Real n2 = dot(Vec3{s.att[1], s.att[2], s.att[3]}, Vec3{s.att[1], s.att[2], s.att[3]}) +
                  s.att[0] * s.att[0];
  const bool ok = finite(s.pos_m) && finite(s.att) && n2 > Real(0.5) && n2 < Real(2);
  if (!admit(Sensor::mocap, s.time_us, ok)) return false;
  if (!cfg_.delay_compensation) {
    fuse_mocap_now(s);
    finish_fusion();
    return true;
  }
  if (!queue_sample(mocap_, s, counters_.sensor[1].rejected_input)) return false;
  if (fuse_due()) finish_fusion();  // else it waits for the horizon: nothing changed yet
  return true;
}

bool Ekf::fuse_baro(const BaroSample& s) noexcept {
  if (!admit(Sensor::baro, s.time_us, finite(s.height_m))) return false;
  if (!cfg_.delay_compensation) {
    fuse_baro_now(s);
    finish_fusion();
    return true;
  }
  if (!queue_sample(baro_, s, counters_.sensor[2].rejected_input)) return false;
  if (fuse_due()) finish_fusion();  // else it waits for the horizon: nothing changed yet
  return true;
}

bool Ekf::fuse_mag(const MagSample& s) noexcept {
  if (!admit(Sensor::mag, s.time_us, finite(s.field_body) && norm(s.field_body) > Real(0))) return false;
  if (!cfg_.delay_compensation) {
    fuse_mag_now(s);
    finish_fusion();
    return true;
  }
  if (!queue_sample(mag_, s, counters_.sensor[3].rejected_input)) return false;
  if (fuse_due()) finish_fusion();  // else it waits for the horizon: nothing changed yet
  return true;
}

void Ekf::finish_fusion() noexcept {
  hygiene();
  update_output();
}

bool Ekf::fuse_due() noexcept {
  const std::uint64_t due = horizon_time_us_ + static_cast<std::uint64_t>(last_dt_s_ * Real(5e5));
  const std::uint32_t before = counters_.sensor[0].fused + counters_.sensor[0].rejected_gate +
                               counters_.sensor[1].fused + counters_.sensor[1].rejected_gate +
                               counters_.sensor[2].fused + counters_.sensor[2].rejected_gate +
                               counters_.sensor[3].fused + counters_.sensor[3].rejected_gate;
  while (!gnss_.empty() && gnss_.front().time_us <= due) {
    hal::enter_stage(probe_, hal::Stage::kNavFuseGnss);
    fuse_gnss_now(gnss_.front());
    gnss_.pop();
  }
  while (!mocap_.empty() && mocap_.front().time_us <= due) {
    hal::enter_stage(probe_, hal::Stage::kNavFuseMocap);
    fuse_mocap_now(mocap_.front());
    mocap_.pop();
  }
  while (!baro_.empty() && baro_.front().time_us <= due) {
    hal::enter_stage(probe_, hal::Stage::kNavFuseBaro);
    fuse_baro_now(baro_.front());
    baro_.pop();
  }
  while (!mag_.empty() && mag_.front().time_us <= due) {
    hal::enter_stage(probe_, hal::Stage::kNavFuseMag);
    fuse_mag_now(mag_.front());
    mag_.pop();
  }
  const std::uint32_t after = counters_.sensor[0].fused + counters_.sensor[0].rejected_gate +
                              counters_.sensor[1].fused + counters_.sensor[1].rejected_gate +
                              counters_.sensor[2].fused + counters_.sensor[2].rejected_gate +
                              counters_.sensor[3].fused + counters_.sensor[3].rejected_gate;
  return after != before;
}

namespace {
/// (innovation / its sigma)^2 / gate^2: above 1 the sample is outside the gate.
Real test_ratio(Real innovation, Real innovation_variance, Real gate_sigma) noexcept {
  return innovation * innovation / (innovation_variance * gate_sigma * gate_sigma);
}
Real max_of(Real a, Real b) noexcept { return b > a ? b : a; }
}  // namespace

void Ekf::fuse_gnss_now(const GnssSample& s) noexcept {
  const std::array<Real, 3> var_pos{cfg_.gnss_pos_xy_m * cfg_.gnss_pos_xy_m,
                                    cfg_.gnss_pos_xy_m * cfg_.gnss_pos_xy_m,
                                    cfg_.gnss_pos_z_m * cfg_.gnss_pos_z_m};
  const std::array<Real, 3> var_vel{cfg_.gnss_vel_mps * cfg_.gnss_vel_mps, cfg_.gnss_vel_mps * cfg_.gnss_vel_mps,
                                    cfg_.gnss_vel_z_mps * cfg_.gnss_vel_z_mps};
  Real worst = Real(0);
  Innovation& in = innovations_[u(static_cast<int>(Sensor::gnss))];
  in.time_us = s.time_us;
  in.n = 6;
  for (int i = 0; i < 3; ++i) {
    const Row hp{1, {kPos + i, 0, 0}, {Real(1), Real(0), Real(0)}};
    const Row hv{1, {kVel + i, 0, 0}, {Real(1), Real(0), Real(0)}};
    in.value[u(i)] = s.pos_m[u(i)] - x_.pos_m[u(i)];
    in.variance[u(i)] = innovation_variance(hp, var_pos[u(i)]);
    in.value[u(i) + 3] = s.vel_mps[u(i)] - x_.vel_mps[u(i)];
    in.variance[u(i) + 3] = innovation_variance(hv, var_vel[u(i)]);
    worst = max_of(worst, test_ratio(in.value[u(i)], in.variance[u(i)], cfg_.gnss_gate_sigma));
    worst = max_of(worst, test_ratio(in.value[u(i) + 3], in.variance[u(i) + 3], cfg_.gnss_gate_sigma));
  }
  if (!gate(Sensor::gnss, worst)) {
    if (reset_due(Sensor::gnss, cfg_.gnss_reset_rejections)) reset_to_gnss(s);
    return;
  }
  for (int i = 0; i < 3; ++i) {
    scalar_update(Row{1, {kPos + i, 0, 0}, {Real(1), Real(0), Real(0)}},
                  s.pos_m[u(i)] - x_.pos_m[u(i)], var_pos[u(i)]);
  }
  for (int i = 0; i < 3; ++i) {
    scalar_update(Row{1, {kVel + i, 0, 0}, {Real(1), Real(0), Real(0)}},
                  s.vel_mps[u(i)] - x_.vel_mps[u(i)], var_vel[u(i)]);
  }
  reset_attitude_error();
  last_position_us_ = s.time_us;
}

void Ekf::fuse_mocap_now(const MocapSample& s) noexcept {
  const Real var_pos = cfg_.mocap_pos_m * cfg_.mocap_pos_m;
  const Real var_att = cfg_.mocap_att_rad * cfg_.mocap_att_rad;
  const Quat q_meas = normalized(s.att);
  // Attitude innovation: the rotation vector of q_est^-1 (x) q_meas, in the body frame, which
  // is the error state itself (H = I on the attitude block).
  Vec3 att_innov = quat_log(multiply(conjugate(x_.att), q_meas));
  Real worst = Real(0);
  Innovation& in = innovations_[u(static_cast<int>(Sensor::mocap))];
  in.time_us = s.time_us;
  in.n = 6;
  for (int i = 0; i < 3; ++i) {
    const Row hp{1, {kPos + i, 0, 0}, {Real(1), Real(0), Real(0)}};
    const Row ha{1, {kAtt + i, 0, 0}, {Real(1), Real(0), Real(0)}};
    in.value[u(i)] = s.pos_m[u(i)] - x_.pos_m[u(i)];
    in.variance[u(i)] = innovation_variance(hp, var_pos);
    in.value[u(i) + 3] = att_innov[u(i)];
    in.variance[u(i) + 3] = innovation_variance(ha, var_att);
    worst = max_of(worst, test_ratio(in.value[u(i)], in.variance[u(i)], cfg_.mocap_gate_sigma));
    worst = max_of(worst, test_ratio(in.value[u(i) + 3], in.variance[u(i) + 3], cfg_.mocap_gate_sigma));
  }
  if (!gate(Sensor::mocap, worst)) {
    if (reset_due(Sensor::mocap, cfg_.mocap_reset_rejections)) reset_to_mocap(s, q_meas);
    return;
  }
  for (int i = 0; i < 3; ++i) {
    scalar_update(Row{1, {kPos + i, 0, 0}, {Real(1), Real(0), Real(0)}},
                  s.pos_m[u(i)] - x_.pos_m[u(i)], var_pos);
  }
  for (int i = 0; i < 3; ++i) {
    att_innov = quat_log(multiply(conjugate(x_.att), q_meas));  // after the previous injection
    scalar_update(Row{1, {kAtt + i, 0, 0}, {Real(1), Real(0), Real(0)}}, att_innov[u(i)],
                  var_att);
  }
  reset_attitude_error();
  last_position_us_ = s.time_us;
}

void Ekf::fuse_baro_now(const BaroSample& s) noexcept {
  const Row h{2, {kPos + 2, kBaroBias, 0}, {Real(1), Real(1), Real(0)}};
  const Real var = cfg_.baro_m * cfg_.baro_m;
  const Real innov = s.height_m - (x_.pos_m[2] + x_.baro_bias_m);
  Innovation& in = innovations_[u(static_cast<int>(Sensor::baro))];
  in.time_us = s.time_us;
  in.n = 1;
  in.value[0] = innov;
  in.variance[0] = innovation_variance(h, var);
  if (!gate(Sensor::baro, test_ratio(innov, innovation_variance(h, var), cfg_.baro_gate_sigma))) return;
  scalar_update(h, innov, var);
  reset_attitude_error();
}

void Ekf::fuse_mag_now(const MagSample& s) noexcept {
  // h(x) = R^T m_earth; with R = R_est exp(dtheta), dh/d(dtheta) = [R_est^T m_earth]x.
  const Real var = cfg_.mag_field * cfg_.mag_field;
  const auto row = [](const Vec3& m_body, int i) {
    const Mat3 sk = skew(m_body);
    return Row{3, {kAtt, kAtt + 1, kAtt + 2}, {sk[u(i)][0], sk[u(i)][1], sk[u(i)][2]}};
  };
  Vec3 predicted = mul_transposed(rotation(x_.att), cfg_.earth_field);
  Real worst = Real(0);
  Innovation& in = innovations_[u(static_cast<int>(Sensor::mag))];
  in.time_us = s.time_us;
  in.n = 3;
  for (int i = 0; i < 3; ++i) {
    in.value[u(i)] = s.field_body[u(i)] - predicted[u(i)];
    in.variance[u(i)] = innovation_variance(row(predicted, i), var);
    worst = max_of(worst, test_ratio(in.value[u(i)], in.variance[u(i)], cfg_.mag_gate_sigma));
  }
  if (!gate(Sensor::mag, worst)) return;
  for (int i = 0; i < 3; ++i) {
    predicted = mul_transposed(rotation(x_.att), cfg_.earth_field);
    scalar_update(row(predicted, i), s.field_body[u(i)] - predicted[u(i)], var);
  }
  reset_attitude_error();
}

StateVector Ekf::covariance_diag() const noexcept {
  StateVector d{};
  for (Idx i = 0; i < u(kStates); ++i) d[i] = P_[i][i];
  return d;
}

EkfHealth Ekf::health() const noexcept {
  EkfHealth h;
  if (!initialised_) return h;
  h.flags = 0;
  if (P_[0][0] + P_[1][1] > cfg_.max_tilt_sigma_rad * cfg_.max_tilt_sigma_rad) h.flags |= kNotAligned;
  if (now_us_ > last_position_us_ && now_us_ - last_position_us_ > cfg_.position_timeout_us)
    h.flags |= kPositionTimeout;
  constexpr std::array<std::uint32_t, kSensors> kRejecting{kRejectingGnss, kRejectingMocap,
                                                           kRejectingBaro, kRejectingMag};
  for (Idx s = 0; s < u(kSensors); ++s)
    if (counters_.sensor[s].consecutive_rejections >= cfg_.rejection_limit) h.flags |= kRejecting[s];
  const Real max_pos_var = cfg_.max_pos_sigma_m * cfg_.max_pos_sigma_m;
  if (variance_at_max_ || P_[u(kPos)][u(kPos)] > max_pos_var ||
      P_[u(kPos) + 1][u(kPos) + 1] > max_pos_var || P_[u(kPos) + 2][u(kPos) + 2] > max_pos_var)
    h.flags |= kCovarianceBlowup;
  if (numerical_fault_) h.flags |= kNumerical;
  if (held_run_ > cfg_.max_held_imu_periods) h.flags |= kImuLost;
  return h;
}

void Ekf::update_output() noexcept {
  // The output predictor: the horizon's nominal state brought to the current time through the
  // IMU intervals still queued (nominal only; the covariance stays on the horizon).
  out_x_ = x_;
  for (std::size_t i = 0; i < imu_.size(); ++i) advance_nominal(out_x_, imu_.at(i), cfg_.gravity_mps2);
  write_output();
}

void Ekf::write_output() noexcept {
  const Nominal& o = out_x_;
  out_.time_us = now_us_;
  out_.pos_m = o.pos_m;
  out_.vel_mps = o.vel_mps;
  out_.att = o.att;
  const Vec3 e = euler_zyx(o.att);
  out_.roll_rad = e[0];
  out_.pitch_rad = e[1];
  out_.yaw_rad = e[2];
  const Increments d = corrected(o, last_imu_);
  const Real inv_dt = Real(1) / last_imu_.dt_s;
  out_.rate_radps = scale(d.dangle_rad, inv_dt);
  out_.specific_force_mps2 = scale(d.dvel_mps, inv_dt);
  out_.gyro_bias_radps = o.gyro_bias_radps;
  out_.accel_bias_mps2 = o.accel_bias_mps2;
  out_.baro_bias_m = o.baro_bias_m;
}

}  // namespace windhover::nav
