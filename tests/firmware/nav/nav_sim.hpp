// The closed simulation of the estimator tests: truth (truth.hpp) -> sensors -> Ekf, period by
// period, with the errors of the horizon's estimate (for NEES) and of the output (against the
// truth at the current time) recorded.
#pragma once

#include <Eigen/Dense>

#include <cmath>
#include <cstdint>
#include <deque>
#include <vector>

#include "firmware/nav/ekf.hpp"
#include "tests/firmware/nav/truth.hpp"

namespace windhover::nav::test {

inline Vec3 to_vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Vector3d to_eigen(const Vec3& v) { return {v[0], v[1], v[2]}; }
inline Quat to_quat(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
inline Eigen::Quaterniond to_eigen(const Quat& q) { return {q[0], q[1], q[2], q[3]}; }

/// The rotation vector of est^-1 true (the EKF's body-frame attitude error) [rad].
inline Eigen::Vector3d attitude_error(const Quat& est, const Eigen::Quaterniond& truth) {
  Eigen::Quaterniond d = to_eigen(est).conjugate() * truth;
  if (d.w() < 0) d.coeffs() = -d.coeffs();
  const Eigen::AngleAxisd aa(d);
  return aa.angle() * aa.axis();
}

enum class Profile { gnss, mocap };

struct SimSpec {
  std::uint64_t seed = 1;
  double duration_s = 60;
  Profile profile = Profile::gnss;
  bool delay_compensation = true;
  int gnss_latency_periods = 12;  ///< 120 ms (PX4 SITL)
  int gnss_every_periods = 20;    ///< 5 Hz
  double outage_from_s = -1, outage_to_s = -1;  ///< no GNSS valid in [from, to)
  /// Initial attitude error [rad]; when zero, drawn from the initial sigma.
  Eigen::Vector3d init_att_error = Eigen::Vector3d::Zero();
  double init_att_sigma = 0.05;
  bool fixed_biases = false;  ///< use the biases below instead of drawing turn-on biases
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero(), accel_bias = Eigen::Vector3d::Zero();
  bool record_nees = false;
  /// The GNSS position sigma the filter is told, when positive (else the truth's white noise).
  double assumed_gnss_xy = -1, assumed_gnss_z = -1;
  /// predict_output() before the period's measurements and update() after them (the split
  /// around the command); the output recorded is the one after predict_output(), what a
  /// command would use.
  bool split = false;
  /// Sensor faults from fault_from_s on: a step in the barometric height, a constant field
  /// added to the magnetometer's (magnetic interference).
  double fault_from_s = -1;
  double baro_step_m = 0;
  Eigen::Vector3d mag_offset = Eigen::Vector3d::Zero();
};

struct StepRecord {
  double t_s;            ///< current time
  double horizon_t_s;    ///< the horizon's time
  double nees;           ///< on the horizon (NaN unless record_nees)
  Eigen::Vector3d pos_err, vel_err, att_err;  ///< output against the truth now [m, m/s, rad]
  Eigen::Vector3d gyro_bias_err, accel_bias_err;  ///< horizon estimate against truth
  Eigen::Vector3d gyro_bias_sigma, accel_bias_sigma, pos_sigma;
  std::uint32_t health;
};

struct TruthSnapshot {
  Kinematics k;
  Eigen::Vector3d bg, ba;
  double bb;
};

inline TruthNoise default_noise() { return TruthNoise{}; }

inline EkfConfig config_for(const TruthNoise& n, bool delay_compensation) {
  EkfConfig c;
  c.gyro_noise_radps_rthz = n.gyro_noise;
  c.accel_noise_mps2_rthz = n.accel_noise;
  c.gyro_bias_walk_radps2_rthz = n.gyro_walk;
  c.accel_bias_walk_mps3_rthz = n.accel_walk;
  c.baro_bias_walk_mps_rthz = n.baro_walk;
  c.gnss_pos_xy_m = n.gnss_xy;
  c.gnss_pos_z_m = n.gnss_z;
  c.gnss_vel_mps = n.gnss_vel;
  c.mocap_pos_m = n.mocap_pos;
  c.mocap_att_rad = n.mocap_att;
  c.baro_m = n.baro;
  c.mag_field = n.mag;
  c.earth_field = to_vec3(n.earth_field);
  c.delay_compensation = delay_compensation;
  c.horizon_periods = 12;
  return c;
}

struct SimResult {
  std::vector<StepRecord> steps;
  EkfCounters counters;
};

inline SimResult simulate(const SimSpec& spec, const TruthNoise& noise = default_noise()) {
  Truth truth(spec.seed, noise);
  if (spec.fixed_biases) truth.set_biases(spec.gyro_bias, spec.accel_bias);
  const Kinematics k0 = kinematics(0);
  EkfInit init;
  init.time_us = 0;
  init.att_sigma_rad = spec.init_att_error.norm() > 0 ? spec.init_att_error.norm() : spec.init_att_sigma;
  init.vel_sigma_mps = 0.5;
  init.pos_sigma_m = 1.0;
  init.gyro_bias_sigma_radps = spec.fixed_biases ? 3 * spec.gyro_bias.cwiseAbs().maxCoeff() : noise.gyro_turn_on;
  init.accel_bias_sigma_mps2 = spec.fixed_biases ? 3 * spec.accel_bias.cwiseAbs().maxCoeff() : noise.accel_turn_on;
  init.baro_bias_sigma_m = noise.baro_turn_on;
  Eigen::Vector3d att_err = spec.init_att_error;
  if (att_err.norm() == 0)
    att_err = spec.init_att_sigma * Eigen::Vector3d(truth.gauss(), truth.gauss(), truth.gauss());
  // true = est (x) exp(e), so est = true (x) exp(-e).
  const Eigen::Quaterniond est = k0.att * Eigen::Quaterniond(Eigen::AngleAxisd(-att_err.norm(), att_err.normalized()));
  init.att = to_quat(est);
  init.vel_mps = to_vec3(k0.vel + init.vel_sigma_mps * Eigen::Vector3d(truth.gauss(), truth.gauss(), truth.gauss()));
  init.pos_m = to_vec3(k0.pos + init.pos_sigma_m * Eigen::Vector3d(truth.gauss(), truth.gauss(), truth.gauss()));

  Ekf ekf;
  EkfConfig cfg = config_for(noise, spec.delay_compensation);
  if (spec.assumed_gnss_xy > 0) cfg.gnss_pos_xy_m = spec.assumed_gnss_xy;
  if (spec.assumed_gnss_z > 0) cfg.gnss_pos_z_m = spec.assumed_gnss_z;
  if (!ekf.init(cfg, init)) return {};

  const int periods = static_cast<int>(std::lround(spec.duration_s / kPeriod_s));
  std::vector<TruthSnapshot> hist(static_cast<std::size_t>(periods) + 1);
  hist[0] = {k0, truth.gyro_bias(), truth.accel_bias(), truth.baro_bias()};
  struct Pending {
    int deliver_k;
    GnssSample s;
  };
  std::deque<Pending> gnss_pending;
  SimResult out;
  out.steps.reserve(static_cast<std::size_t>(periods));
  for (int k = 1; k <= periods; ++k) {
    const double t0 = (k - 1) * kPeriod_s, t = k * kPeriod_s;
    const std::uint64_t t_us = static_cast<std::uint64_t>(k) * 10'000u;
    const Eigen::Vector3d bg = truth.gyro_bias(), ba = truth.accel_bias();
    const ImuIntegrals m = truth.imu(t0);
    const ImuDelta imu{t_us, kPeriod_s, to_vec3(m.dangle), to_vec3(m.dvel)};
    if (spec.split) {
      ekf.predict_output(imu);
    } else {
      ekf.predict(imu);
    }
    const NavState command_state = ekf.state();
    const Kinematics kin = kinematics(t);
    hist[static_cast<std::size_t>(k)] = {kin, bg, ba, truth.baro_bias()};

    const bool fault = spec.fault_from_s >= 0 && t >= spec.fault_from_s;
    ekf.fuse_mag(MagSample{t_us, to_vec3(truth.mag(kin) + (fault ? spec.mag_offset : Eigen::Vector3d::Zero()))});
    if (k % 2 == 0) ekf.fuse_baro(BaroSample{t_us, truth.baro(kin) + (fault ? spec.baro_step_m : 0.0)});  // 50 Hz
    if (spec.profile == Profile::gnss) {
      const bool outage = t >= spec.outage_from_s && t < spec.outage_to_s;
      if (k % spec.gnss_every_periods == 0 && !outage)
        gnss_pending.push_back({k + spec.gnss_latency_periods,
                                GnssSample{t_us, to_vec3(truth.gnss_pos(kin)), to_vec3(truth.gnss_vel(kin))}});
      while (!gnss_pending.empty() && gnss_pending.front().deliver_k <= k) {
        ekf.fuse_gnss(gnss_pending.front().s);
        gnss_pending.pop_front();
      }
    } else if (k >= 2) {  // mocap at 100 Hz, one period (10 ms) late
      const Kinematics late = kinematics(t - kPeriod_s);
      ekf.fuse_mocap(MocapSample{t_us - 10'000u, to_vec3(truth.mocap_pos(late)), to_quat(truth.mocap_att(late))});
    }

    if (spec.split) ekf.update();

    StepRecord r{};
    r.t_s = t;
    const auto hk = static_cast<std::size_t>(ekf.horizon_time_us() / 10'000u);
    r.horizon_t_s = static_cast<double>(hk) * kPeriod_s;
    const TruthSnapshot& h = hist[hk];
    const Nominal& x = ekf.horizon_state();
    Eigen::Matrix<double, kStates, 1> e;
    e.segment<3>(kAtt) = attitude_error(x.att, h.k.att);
    e.segment<3>(kVel) = h.k.vel - to_eigen(x.vel_mps);
    e.segment<3>(kPos) = h.k.pos - to_eigen(x.pos_m);
    e.segment<3>(kGyroBias) = h.bg - to_eigen(x.gyro_bias_radps);
    e.segment<3>(kAccelBias) = h.ba - to_eigen(x.accel_bias_mps2);
    e(kBaroBias) = h.bb - x.baro_bias_m;
    r.gyro_bias_err = e.segment<3>(kGyroBias);
    r.accel_bias_err = e.segment<3>(kAccelBias);
    const Covariance& pc = ekf.covariance();
    Eigen::Matrix<double, kStates, kStates> p;
    for (int i = 0; i < kStates; ++i)
      for (int j = 0; j < kStates; ++j) p(i, j) = pc[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    r.gyro_bias_sigma = p.diagonal().segment<3>(kGyroBias).cwiseSqrt();
    r.accel_bias_sigma = p.diagonal().segment<3>(kAccelBias).cwiseSqrt();
    r.pos_sigma = p.diagonal().segment<3>(kPos).cwiseSqrt();
    r.nees = spec.record_nees ? e.dot(p.ldlt().solve(e)) : std::nan("");
    const NavState& s = spec.split ? command_state : ekf.state();
    r.pos_err = kin.pos - to_eigen(s.pos_m);
    r.vel_err = kin.vel - to_eigen(s.vel_mps);
    r.att_err = attitude_error(s.att, kin.att);
    r.health = ekf.health().flags;
    out.steps.push_back(r);
  }
  out.counters = ekf.counters();
  return out;
}

/// chi-square quantile with k degrees of freedom (Wilson-Hilferty; within 0.5 % of the exact
/// value for k >= 10 at these probabilities).
inline double chi2_quantile(double k, double z_normal) {
  const double a = 2.0 / (9.0 * k);
  const double c = 1 - a + z_normal * std::sqrt(a);
  return k * c * c * c;
}
inline constexpr double kZ975 = 1.959963984540054;

}  // namespace windhover::nav::test
