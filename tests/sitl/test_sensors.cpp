// The sensor models of sitl/sensors/ against their definitions: per-sample sigma of white noise
// = density / sqrt(dt), random walks growing as q sqrt(t), the Gauss-Markov correlation time,
// IMU deltas that integrate back to the truth's attitude and velocity in a rotating,
// accelerating flight, GNSS rate and latency to the tick, outages, the other sensors' noise-free
// values, seed determinism, and an ideal suite that changes nothing.
//
// Statistical tolerances: with N independent samples the sample standard deviation has a
// relative standard error of 1 / sqrt(2 N); each bound below is at least 4 of those, with the
// seeds fixed, so the tests are deterministic and a wrong model (a missing sqrt(dt), a wrong
// tau) fails them by far more.
#include "sitl/sensors/sensor_suite.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sitl/plant.hpp"
#include "sitl/sensors/noise_process.hpp"
#include "sitl/sensors/rotation.hpp"

namespace windhover::sitl {
namespace {

double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

ImuParams quiet_imu() {
  ImuParams p;
  p.enabled = true;
  p.gyro_noise_density_radps_rthz = 0.0;
  p.gyro_random_walk_radps2_rthz = 0.0;
  p.gyro_turn_on_bias_radps = 0.0;
  p.accel_noise_density_mps2_rthz = 0.0;
  p.accel_random_walk_mps3_rthz = 0.0;
  p.accel_turn_on_bias_mps2 = 0.0;
  return p;
}

SensorSuiteParams quiet_gnss_profile() {
  SensorSuiteParams s = sensor_profile_params(SensorProfile::kGnss);
  s.imu = quiet_imu();
  s.gnss.pos_noise_h_m = s.gnss.pos_noise_v_m = 0.0;
  s.gnss.vel_noise_h_mps = s.gnss.vel_noise_v_mps = 0.0;
  s.gnss.pos_bias_h_m = s.gnss.pos_bias_v_m = 0.0;
  s.baro.noise_m = s.baro.drift_m = 0.0;
  s.mag.noise_density_gauss_rthz = 0.0;
  s.mocap.enabled = true;
  s.mocap.pos_noise_m = s.mocap.att_noise_rad = 0.0;
  return s;
}

/// Rotor speeds that roll, pitch, yaw and climb at once, changing every period.
RotorSpeeds manoeuvre(double t) {
  const double w0 = 215.0;
  return {w0 + 12.0 * std::sin(2.1 * t), w0 + 9.0 * std::cos(3.3 * t), w0 - 10.0 * std::sin(1.7 * t) + 6.0,
          w0 + 8.0 * std::sin(4.1 * t + 0.5)};
}

double max_abs_diff(const Mat3& a, const Mat3& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) m = std::max(m, std::abs(a[i][j] - b[i][j]));
  }
  return m;
}

TEST(SensorNoise, WhiteSigmaIsDensityOverSqrtDt) {
  EXPECT_DOUBLE_EQ(white_sigma(4.0e-3, 1.0e-3), 4.0e-3 / std::sqrt(1.0e-3));
  // Through the IMU at rest (level, no rotation): per-sample rate and specific-force noise at
  // 1 kHz, and the delta-angle per 10 ms period, whose sigma is N sqrt(T).
  ImuParams p = quiet_imu();
  p.gyro_noise_density_radps_rthz = 3.39198e-4;
  p.accel_noise_density_mps2_rthz = 4.0e-3;
  constexpr double kStep = 1.0e-3;
  ImuModel imu(p, 7, kStep);
  State x;
  std::vector<double> rate, force, dangle;
  constexpr int kPeriods = 20000;  // 200 000 samples per axis
  for (int k = 0; k < kPeriods; ++k) {
    imu.begin_period();
    for (int j = 0; j < 10; ++j) {
      imu.sample_step(x, x);
      rate.push_back(imu.last_rate_radps()[0]);
      force.push_back(imu.last_specific_force_mps2()[1]);
    }
    dangle.push_back(imu.end_period(0.0).delta_angle_rad[2]);
  }
  // 200 000 samples: relative standard error 0.16 %; 20 000: 0.5 %.
  EXPECT_NEAR(rms(rate) / (p.gyro_noise_density_radps_rthz / std::sqrt(kStep)), 1.0, 0.01);
  EXPECT_NEAR(rms(force) / (p.accel_noise_density_mps2_rthz / std::sqrt(kStep)), 1.0, 0.01);
  EXPECT_NEAR(rms(dangle) / (p.gyro_noise_density_radps_rthz * std::sqrt(10 * kStep)), 1.0, 0.025);
}

TEST(SensorNoise, RandomWalkGrowsAsSigmaSqrtT) {
  constexpr double kQ = 3.8765e-5;  // the ADIS16448's gyro random walk
  constexpr double kDt = 0.01;
  constexpr int kWalks = 2000;  // relative standard error of the sigma: 1.6 %
  const int checkpoints[] = {100, 400, 1600};  // t = 1, 4, 16 s
  std::vector<std::vector<double>> at(3);
  for (int w = 0; w < kWalks; ++w) {
    GaussianNoise rng(sensor_stream_seed(11, static_cast<std::uint64_t>(w)));
    RandomWalk b(kQ, kDt, 0.0);
    for (int k = 1; k <= 1600; ++k) {
      b.step(rng);
      for (std::size_t c = 0; c < 3; ++c) {
        if (k == checkpoints[c]) at[c].push_back(b.value());
      }
    }
  }
  for (std::size_t c = 0; c < 3; ++c) {
    const double t = checkpoints[c] * kDt;
    EXPECT_NEAR(rms(at[c]) / (kQ * std::sqrt(t)), 1.0, 0.07) << "t = " << t;
  }
}

TEST(SensorNoise, ImuBiasWalksFromItsTurnOnDraw) {
  // The IMU's gyro bias over 1 s: sigma^2 = turn-on^2 + q^2 t, over 3 axes x 300 units.
  ImuParams p = quiet_imu();
  p.gyro_turn_on_bias_radps = 1.0e-3;
  p.gyro_random_walk_radps2_rthz = 2.0e-3;
  std::vector<double> b0, b1;
  for (std::uint64_t s = 0; s < 300; ++s) {
    ImuModel imu(p, sensor_stream_seed(5, s), 1.0e-3);
    for (double v : imu.gyro_bias_radps()) b0.push_back(v);
    State x;
    for (int j = 0; j < 1000; ++j) imu.sample_step(x, x);
    for (double v : imu.gyro_bias_radps()) b1.push_back(v);
  }
  // 900 samples: relative standard error 2.4 %.
  EXPECT_NEAR(rms(b0) / 1.0e-3, 1.0, 0.1);
  EXPECT_NEAR(rms(b1) / std::sqrt(1.0e-6 + 4.0e-6 * 1.0), 1.0, 0.1);
}

TEST(SensorNoise, GaussMarkovCorrelationTimeAndSigma) {
  constexpr double kSigma = 0.5;
  constexpr double kTau = 20.0;
  constexpr double kDt = 1.0;
  constexpr int kN = 400000;
  GaussianNoise rng(3);
  GaussMarkov b(kSigma, kTau, kDt, rng);
  std::vector<double> x;
  x.reserve(kN);
  for (int k = 0; k < kN; ++k) x.push_back(b.step(rng));
  double s00 = 0.0, s01 = 0.0, s0t = 0.0;
  const auto lag = static_cast<std::size_t>(kTau / kDt);
  for (std::size_t k = 0; k + lag < x.size(); ++k) {
    s00 += x[k] * x[k];
    s01 += x[k] * x[k + 1];
    s0t += x[k] * x[k + lag];
  }
  // tau from the lag-1 regression a = exp(-dt / tau): standard error about 1 % here.
  const double tau_hat = -kDt / std::log(s01 / s00);
  EXPECT_NEAR(tau_hat / kTau, 1.0, 0.05);
  // The autocorrelation at lag tau is 1/e.
  EXPECT_NEAR(s0t / s00, std::exp(-1.0), 0.03);
  // Stationary sigma; the samples are correlated over ~tau, so N / (2 tau) are independent.
  EXPECT_NEAR(rms(x) / kSigma, 1.0, 0.04);
}

TEST(Imu, DeltasIntegrateToTheTruthInARotatingAcceleratingFlight) {
  CalmAir air;
  PlantConfig cfg;
  cfg.sensors = sensor_profile_params(SensorProfile::kMocap);
  cfg.sensors.imu = quiet_imu();
  Plant plant(cfg, air);
  Mat3 r = attitude_dcm(plant.state().att_rad);
  Vec3 v = plant.state().vel_mps;
  double max_att = 0.0, max_acc = 0.0, err_r = 0.0, err_v = 0.0;
  for (int k = 0; k < 150; ++k) {
    plant.set_rotor_speeds(manoeuvre(plant.time_s()));
    const Vec3 v_before = plant.state().vel_mps;
    plant.step_period();
    const ImuSample& s = plant.sensors().output().imu;
    ASSERT_TRUE(s.fresh);
    EXPECT_NEAR(s.interval_s, cfg.period_s, 1e-15);
    EXPECT_NEAR(s.t_valid_s, plant.time_s(), 1e-12);
    const Vec3 dv_world = mul(r, s.delta_velocity_mps);
    for (std::size_t i = 0; i < 3; ++i) v[i] += dv_world[i];
    v[2] -= kGravity_mps2 * cfg.period_s;
    r = mul(r, exp_so3(s.delta_angle_rad));
    const State& x = plant.state();
    err_r = std::max(err_r, max_abs_diff(r, attitude_dcm(x.att_rad)));
    for (std::size_t i = 0; i < 3; ++i) {
      err_v = std::max(err_v, std::abs(v[i] - x.vel_mps[i]));
      max_att = std::max(max_att, std::abs(x.att_rad[i]));
      max_acc = std::max(max_acc, std::abs(x.vel_mps[i] - v_before[i]) / cfg.period_s);
    }
  }
  // The flight rotates and accelerates (not a trivial pass) ...
  EXPECT_GT(max_att, 0.3);
  EXPECT_GT(max_acc, 2.0);
  // ... and the deltas, chained over 150 periods, give back the integrated truth.
  EXPECT_LT(err_r, 1e-10);
  EXPECT_LT(err_v, 1e-9);
}

TEST(Imu, SpecificForceExcludesGravity) {
  // Free fall reads zero; a level hover reads +g along the body Z axis.
  CalmAir air;
  PlantConfig cfg;
  cfg.sensors = sensor_profile_params(SensorProfile::kMocap);
  cfg.sensors.imu = quiet_imu();
  Plant fall(cfg, air);
  fall.step_period();
  for (double d : fall.sensors().output().imu.delta_velocity_mps) EXPECT_NEAR(d, 0.0, 1e-12);
  Plant hover(cfg, air);
  const double w = std::sqrt(cfg.airframe.mass_kg * kGravity_mps2 / (4.0 * cfg.airframe.thrust_coeff_Ns2));
  hover.set_rotor_speeds({w, w, w, w});
  hover.step_period();
  const Vec3 dv = hover.sensors().output().imu.delta_velocity_mps;
  EXPECT_NEAR(dv[0], 0.0, 1e-12);
  EXPECT_NEAR(dv[1], 0.0, 1e-12);
  EXPECT_NEAR(dv[2], kGravity_mps2 * cfg.period_s, 1e-12);
}

TEST(Imu, LatencyDelaysTheDeltasByWholePeriods) {
  CalmAir air;
  PlantConfig a_cfg;
  a_cfg.sensors = sensor_profile_params(SensorProfile::kMocap);
  PlantConfig b_cfg = a_cfg;
  b_cfg.sensors.imu.latency_s = 0.03;
  Plant a(a_cfg, air), b(b_cfg, air);
  std::vector<ImuSample> from_a;
  for (int k = 1; k <= 40; ++k) {
    a.set_rotor_speeds(manoeuvre(a.time_s()));
    b.set_rotor_speeds(manoeuvre(b.time_s()));
    a.step_period();
    b.step_period();
    from_a.push_back(a.sensors().output().imu);
    const ImuSample& s = b.sensors().output().imu;
    ASSERT_EQ(s.fresh, k >= 4) << k;
    if (!s.fresh) continue;
    const ImuSample& ref = from_a[static_cast<std::size_t>(k - 4)];
    EXPECT_EQ(s.t_valid_s, ref.t_valid_s);
    EXPECT_EQ(s.delta_angle_rad, ref.delta_angle_rad);
    EXPECT_EQ(s.delta_velocity_mps, ref.delta_velocity_mps);
  }
}

struct Recorded {
  std::vector<State> truth;  // per tick, tick 0 included
  std::vector<SensorOutput> out;
};

Recorded fly(const SensorSuiteParams& s, int ticks, std::uint64_t seed = 1) {
  CalmAir air;
  PlantConfig cfg;
  cfg.sensors = s;
  cfg.sensors.seed = seed;
  Plant plant(cfg, air);
  Recorded r;
  r.truth.push_back(plant.state());
  r.out.push_back(plant.sensors().output());
  for (int k = 0; k < ticks; ++k) {
    plant.set_rotor_speeds(manoeuvre(plant.time_s()));
    plant.step_period();
    r.truth.push_back(plant.state());
    r.out.push_back(plant.sensors().output());
  }
  return r;
}

TEST(Gnss, RateAndLatencyExact) {
  for (const auto& [rate_hz, latency_s] : {std::pair{5.0, 0.12}, std::pair{10.0, 0.1}, std::pair{5.0, 0.0}}) {
    SensorSuiteParams s = quiet_gnss_profile();
    s.gnss.rate_hz = rate_hz;
    s.gnss.latency_s = latency_s;
    const Recorded r = fly(s, 300);
    const int every = static_cast<int>(std::lround(100.0 / rate_hz));
    const int lag = static_cast<int>(std::lround(latency_s * 100.0));
    int fixes = 0;
    for (int k = 0; k <= 300; ++k) {
      const GnssSample& g = r.out[static_cast<std::size_t>(k)].gnss;
      ASSERT_EQ(g.fresh, k % every == 0 && k >= lag) << "rate " << rate_hz << " tick " << k;
      if (!g.fresh) continue;
      ++fixes;
      // Time of validity = sample time - latency, and the fix is the truth of that instant.
      EXPECT_NEAR(g.t_valid_s, k * 0.01 - latency_s, 1e-12);
      const State& x = r.truth[static_cast<std::size_t>(k - lag)];
      EXPECT_EQ(g.pos_m, x.pos_m);
      EXPECT_EQ(g.vel_mps, x.vel_mps);
    }
    EXPECT_EQ(fixes, 300 / every - (lag + every - 1) / every + 1) << rate_hz;
  }
}

TEST(Gnss, NoFixDuringAnOutage) {
  SensorSuiteParams s = quiet_gnss_profile();
  s.gnss.outage_count = 1;
  s.gnss.outages[0] = {1.0, 2.0};
  const Recorded r = fly(s, 300);
  for (int k = 0; k <= 300; ++k) {
    const GnssSample& g = r.out[static_cast<std::size_t>(k)].gnss;
    const bool due = k % 20 == 0 && k >= 12;
    const double t_valid = (k - 12) * 0.01;
    EXPECT_EQ(g.fresh, due && !(t_valid >= 1.0 - 1e-9 && t_valid < 2.0 - 1e-9)) << k;
  }
}

TEST(Gnss, BiasIsGaussMarkovAcrossFixes) {
  // Noise-free apart from the bias: the error of successive fixes is the Gauss-Markov process,
  // its correlation over one 0.2 s interval exp(-0.2 / tau).
  SensorSuiteParams s = quiet_gnss_profile();
  s.gnss.pos_bias_h_m = 1.0;
  s.gnss.bias_correlation_s = 2.0;
  s.gnss.latency_s = 0.0;
  const Recorded r = fly(s, 40000);
  std::vector<double> e;
  for (std::size_t k = 0; k < r.out.size(); ++k) {
    if (r.out[k].gnss.fresh) e.push_back(r.out[k].gnss.pos_m[0] - r.truth[k].pos_m[0]);
  }
  double s00 = 0.0, s01 = 0.0;
  for (std::size_t k = 0; k + 1 < e.size(); ++k) {
    s00 += e[k] * e[k];
    s01 += e[k] * e[k + 1];
  }
  EXPECT_NEAR(-0.2 / std::log(s01 / s00), 2.0, 0.25);  // 2001 fixes, ~200 independent
  EXPECT_NEAR(rms(e), 1.0, 0.2);
}

TEST(Sensors, OtherSensorsNoiseFreeValues) {
  const Recorded r = fly(quiet_gnss_profile(), 100);
  const MagParams mp{};
  for (std::size_t k = 1; k < r.out.size(); ++k) {
    const SensorOutput& o = r.out[k];
    const State& x = r.truth[k];
    // 100 Hz with no latency: every tick.
    ASSERT_TRUE(o.mag.fresh);
    ASSERT_TRUE(o.mocap.fresh);
    ASSERT_EQ(o.baro.fresh, k % 2 == 0);
    const Vec3 mag = o.mag.field_gauss;
    EXPECT_NEAR(std::sqrt(mag[0] * mag[0] + mag[1] * mag[1] + mag[2] * mag[2]), mp.field_gauss, 1e-12);
    const double inc = mp.inclination_deg * kDegToRad, dec = mp.declination_deg * kDegToRad;
    const Vec3 earth = {mp.field_gauss * std::cos(inc) * std::sin(dec), mp.field_gauss * std::cos(inc) * std::cos(dec),
                        -mp.field_gauss * std::sin(inc)};
    const Vec3 back = mul(attitude_dcm(x.att_rad), mag);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(back[i], earth[i], 1e-12);
    if (o.baro.fresh) {
      EXPECT_EQ(o.baro.altitude_m, x.pos_m[2]);
    }
    // Motion capture: 10 ms latency, the truth of the previous tick.
    EXPECT_NEAR(o.mocap.t_valid_s, static_cast<double>(k - 1) * 0.01, 1e-12);
    EXPECT_EQ(o.mocap.pos_m, r.truth[k - 1].pos_m);
    EXPECT_LT(max_abs_diff(dcm_of_quat(o.mocap.quat_wxyz), attitude_dcm(r.truth[k - 1].att_rad)), 1e-12);
  }
  // ISA: 101325 Pa at 0 m, 89874.6 Pa at 1000 m.
  EXPECT_DOUBLE_EQ(isa_pressure_pa(101325.0, 288.15, 0.0), 101325.0);
  EXPECT_NEAR(isa_pressure_pa(101325.0, 288.15, 1000.0), 89874.6, 0.5);
}

TEST(Sensors, TheBodyFrameCarriesTheThrustOfTheDynamics) {
  // R e_z is the thrust direction of (37)-(39) for any yaw, and small roll/pitch/yaw rotations
  // turn about body X/Y/Z with the paper's signs.
  for (const Vec3 att : {Vec3{0.3, -0.2, 1.1}, Vec3{-0.5, 0.4, -2.5}}) {
    const Mat3 r = attitude_dcm(att);
    EXPECT_NEAR(r[0][2], -std::sin(att[1]) * std::cos(att[0]), 1e-15);
    EXPECT_NEAR(r[1][2], std::sin(att[0]), 1e-15);
    EXPECT_NEAR(r[2][2], std::cos(att[1]) * std::cos(att[0]), 1e-15);
  }
  const Vec3 w = log_so3(mul(transpose(attitude_dcm({0.0, 0.0, 0.0})), attitude_dcm({1e-3, 2e-3, 3e-3})));
  // (to first order: the products of the angles, ~1e-6, are the Euler sequence's own)
  EXPECT_NEAR(w[0], 1e-3, 1e-5);
  EXPECT_NEAR(w[1], 2e-3, 1e-5);
  EXPECT_NEAR(w[2], 3e-3, 1e-5);
  // log and exp are inverse up to pi.
  for (const Vec3 v : {Vec3{0.1, -0.2, 0.3}, Vec3{3.0, 0.5, -0.2}, Vec3{1e-9, 0.0, 0.0}}) {
    const Vec3 u = log_so3(exp_so3(v));
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(u[i], v[i], 1e-12);
  }
}

bool same(const SensorOutput& a, const SensorOutput& b) {
  return a.imu.delta_angle_rad == b.imu.delta_angle_rad && a.imu.delta_velocity_mps == b.imu.delta_velocity_mps &&
         a.gnss.pos_m == b.gnss.pos_m && a.gnss.vel_mps == b.gnss.vel_mps && a.baro.altitude_m == b.baro.altitude_m &&
         a.mag.field_gauss == b.mag.field_gauss;
}

TEST(Sensors, SameSeedSameSamplesOtherSeedOthers) {
  const SensorSuiteParams s = sensor_profile_params(SensorProfile::kGnss);
  const Recorded a = fly(s, 200, 42);
  const Recorded b = fly(s, 200, 42);
  const Recorded c = fly(s, 200, 43);
  int differ = 0;
  for (std::size_t k = 1; k < a.out.size(); ++k) {
    EXPECT_TRUE(same(a.out[k], b.out[k])) << k;
    if (!same(a.out[k], c.out[k])) ++differ;
  }
  EXPECT_EQ(differ, 200);
  // The sensors do not touch the physics.
  EXPECT_EQ(a.truth.back().pos_m, c.truth.back().pos_m);
}

TEST(Sensors, IdealSuiteProducesNothingAndChangesNothing) {
  CalmAir air;
  PlantConfig with;
  with.sensors = sensor_profile_params(SensorProfile::kIdeal);
  PlantConfig gnss = with;
  gnss.sensors = sensor_profile_params(SensorProfile::kGnss);
  Plant a(with, air), b(gnss, air);
  EXPECT_FALSE(a.sensors().active());
  for (int k = 0; k < 200; ++k) {
    a.set_rotor_speeds(manoeuvre(a.time_s()));
    b.set_rotor_speeds(manoeuvre(b.time_s()));
    a.step_period();
    b.step_period();
    const SensorOutput& o = a.sensors().output();
    EXPECT_FALSE(o.imu.fresh || o.gnss.fresh || o.mocap.fresh || o.baro.fresh || o.mag.fresh);
    EXPECT_EQ(a.state().pos_m, b.state().pos_m);
    EXPECT_EQ(a.state().att_rad, b.state().att_rad);
    EXPECT_EQ(a.sense().acc_mps2, b.sense().acc_mps2);
  }
}

TEST(Sensors, ParametersOffThePeriodGridAreNamed) {
  SensorSuiteParams s = sensor_profile_params(SensorProfile::kGnss);
  EXPECT_FALSE(check_sensor_params(s, 0.01).has_value());
  s.gnss.rate_hz = 3.0;
  ASSERT_TRUE(check_sensor_params(s, 0.01).has_value());
  EXPECT_EQ(std::string(*check_sensor_params(s, 0.01)).rfind("gnss.rate_hz", 0), 0U);
  s.gnss.rate_hz = 5.0;
  s.gnss.latency_s = 0.125;
  EXPECT_EQ(std::string(*check_sensor_params(s, 0.01)).rfind("gnss.latency_s", 0), 0U);
  s.gnss.latency_s = 2.0;
  EXPECT_TRUE(check_sensor_params(s, 0.01).has_value());
}

}  // namespace
}  // namespace windhover::sitl
