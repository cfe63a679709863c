// A physically consistent truth for the estimator's tests: a smooth 3-D trajectory with
// rotation, its exact IMU integrals per 10 ms period (integrated at 1 kHz, Simpson's rule on
// every millisecond), seeded noise and biases, and the sensors the EKF fuses, GNSS with its
// latency. Written with Eigen and <cmath>, independently of firmware/nav's own arithmetic, so
// a rotation or sign error in the filter cannot hide by being made the same way here.
//
// Frames: world z up, gravity -9.81 on z; attitude body to world, R = Rz(yaw) Ry(pitch) Rx(roll)
// of right-handed rotations; the accelerometer measures the specific force R^T (a - g) in the
// body frame, the gyro the body rate.
#pragma once

#include <Eigen/Dense>

#include <cmath>
#include <cstdint>
#include <random>

namespace windhover::nav::test {

inline constexpr double kG = 9.81;
inline constexpr double kPeriod_s = 0.01;
inline constexpr int kSubsteps = 10;  // 1 kHz

/// The sensor set and its noise (1 sigma; densities per sqrt(Hz)). Defaults equal the EKF's
/// (firmware/nav/ekf.hpp) so a consistency test compares the filter with the truth it models.
struct TruthNoise {
  double gyro_noise = 8.727e-4, accel_noise = 6.37e-3;
  double gyro_walk = 3.88e-5, accel_walk = 6e-3, baro_walk = 2e-3;
  double gyro_turn_on = 0.5 * M_PI / 180.0;  // ADIS16448 turn-on bias, per axis
  double accel_turn_on = 0.196;
  double baro_turn_on = 1.0;
  double gnss_xy = 0.3, gnss_z = 0.5, gnss_vel = 0.1;
  /// A first-order Gauss-Markov bias on the GNSS position (stationary sigma, correlation time;
  /// PX4's Gazebo GPS correlates its bias over 60 s), stepped once per GNSS sample of 0.2 s.
  /// Off (0) unless a test turns it on; then the filter, which models white GNSS noise, is
  /// told less than the truth.
  double gnss_bias_xy = 0, gnss_bias_z = 0, gnss_bias_tau_s = 60, gnss_sample_s = 0.2;
  double mocap_pos = 0.002, mocap_att = 0.005;
  double baro = 0.1, mag = 0.01;
  Eigen::Vector3d earth_field{0.21, 0.0, -0.43};
};

struct Kinematics {
  Eigen::Vector3d pos, vel, acc;
  Eigen::Quaterniond att;
  Eigen::Vector3d rate_body;  ///< [rad/s]
};

/// The trajectory: Lissajous-like position, roll/pitch oscillating by up to 17 deg, yaw turning.
inline Kinematics kinematics(double t) {
  Kinematics k;
  const double ax = 10, wx = 0.30, ay = 8, wy = 0.40, az = 2, wz = 0.50;
  k.pos = {ax * std::sin(wx * t), ay * std::sin(wy * t + 0.5), 5 + az * std::sin(wz * t)};
  k.vel = {ax * wx * std::cos(wx * t), ay * wy * std::cos(wy * t + 0.5), az * wz * std::cos(wz * t)};
  k.acc = {-ax * wx * wx * std::sin(wx * t), -ay * wy * wy * std::sin(wy * t + 0.5),
           -az * wz * wz * std::sin(wz * t)};
  const double r = 0.30 * std::sin(0.7 * t), rd = 0.30 * 0.7 * std::cos(0.7 * t);
  const double p = 0.25 * std::sin(0.5 * t + 1.0), pd = 0.25 * 0.5 * std::cos(0.5 * t + 1.0);
  const double y = 0.3 * t + 0.6 * std::sin(0.2 * t), yd = 0.3 + 0.6 * 0.2 * std::cos(0.2 * t);
  k.att = Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX());
  // Body rates of Z-Y-X Euler rates.
  k.rate_body = {rd - yd * std::sin(p), pd * std::cos(r) + yd * std::sin(r) * std::cos(p),
                 -pd * std::sin(r) + yd * std::cos(r) * std::cos(p)};
  return k;
}

inline Eigen::Vector3d specific_force_body(const Kinematics& k) {
  return k.att.conjugate() * (k.acc + Eigen::Vector3d(0, 0, kG));
}

/// The IMU's integrals over a period in the convention of the plant's IMU (docs/model.md "IMU",
/// DroneCAN RawIMU): the rotation vector of the period's rotation, and the specific force
/// integrated in the body frame at the period's start, R0^T (a + g) (Simpson's rule at 1 kHz).
struct ImuIntegrals {
  Eigen::Vector3d dangle, dvel;
};
inline ImuIntegrals exact_imu(double t0) {
  ImuIntegrals out{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const double h = kPeriod_s / kSubsteps;
  const Eigen::Quaterniond q0 = kinematics(t0).att;
  const Eigen::AngleAxisd turn(q0.conjugate() * kinematics(t0 + kPeriod_s).att);
  out.dangle = turn.angle() * turn.axis();
  const auto f_start = [&q0](const Kinematics& k) { return Eigen::Vector3d(q0.conjugate() * (k.acc + Eigen::Vector3d(0, 0, kG))); };
  for (int i = 0; i < kSubsteps; ++i) {
    const double a = t0 + i * h;
    const Kinematics k0 = kinematics(a), km = kinematics(a + 0.5 * h), k1 = kinematics(a + h);
    out.dvel += h / 6 * (f_start(k0) + 4 * f_start(km) + f_start(k1));
  }
  return out;
}

/// Seeded sensor errors: turn-on biases and their random walks, white noise.
class Truth {
 public:
  Truth(std::uint64_t seed, const TruthNoise& n) : rng_(seed), n_(n) {
    for (int i = 0; i < 3; ++i) {
      gyro_bias_[i] = n_.gyro_turn_on * gauss();
      accel_bias_[i] = n_.accel_turn_on * gauss();
    }
    baro_bias_ = n_.baro_turn_on * gauss();
  }

  /// The IMU sample of the period [t0, t0 + 10 ms] with noise and the biases of the period;
  /// then the biases walk on.
  ImuIntegrals imu(double t0) {
    ImuIntegrals m = exact_imu(t0);
    const double sq = std::sqrt(kPeriod_s);
    for (int i = 0; i < 3; ++i) {
      m.dangle[i] += gyro_bias_[i] * kPeriod_s + n_.gyro_noise * sq * gauss();
      m.dvel[i] += accel_bias_[i] * kPeriod_s + n_.accel_noise * sq * gauss();
      gyro_bias_[i] += n_.gyro_walk * sq * gauss();
      accel_bias_[i] += n_.accel_walk * sq * gauss();
    }
    baro_bias_ += n_.baro_walk * sq * gauss();
    return m;
  }
  Eigen::Vector3d gnss_pos(const Kinematics& k) {
    if (n_.gnss_bias_xy > 0 || n_.gnss_bias_z > 0) {  // no draws otherwise: white-only runs unchanged
      const double a = std::exp(-n_.gnss_sample_s / n_.gnss_bias_tau_s), b = std::sqrt(1 - a * a);
      const Eigen::Vector3d sigma(n_.gnss_bias_xy, n_.gnss_bias_xy, n_.gnss_bias_z);
      for (int i = 0; i < 3; ++i) gnss_bias_[i] = a * gnss_bias_[i] + b * sigma[i] * gauss();
    }
    return k.pos + gnss_bias_ +
           Eigen::Vector3d(n_.gnss_xy * gauss(), n_.gnss_xy * gauss(), n_.gnss_z * gauss());
  }
  Eigen::Vector3d gnss_vel(const Kinematics& k) {
    return k.vel + n_.gnss_vel * Eigen::Vector3d(gauss(), gauss(), gauss());
  }
  Eigen::Vector3d mocap_pos(const Kinematics& k) {
    return k.pos + n_.mocap_pos * Eigen::Vector3d(gauss(), gauss(), gauss());
  }
  Eigen::Quaterniond mocap_att(const Kinematics& k) {
    const Eigen::Vector3d e = n_.mocap_att * Eigen::Vector3d(gauss(), gauss(), gauss());
    return k.att * Eigen::Quaterniond(Eigen::AngleAxisd(e.norm(), e.normalized()));
  }
  double baro(const Kinematics& k) { return k.pos.z() + baro_bias_ + n_.baro * gauss(); }
  Eigen::Vector3d mag(const Kinematics& k) {
    return k.att.conjugate() * n_.earth_field + n_.mag * Eigen::Vector3d(gauss(), gauss(), gauss());
  }

  /// The biases the next imu() call applies (read them before the call).
  Eigen::Vector3d gyro_bias() const { return gyro_bias_; }
  Eigen::Vector3d accel_bias() const { return accel_bias_; }
  double baro_bias() const { return baro_bias_; }
  void set_biases(const Eigen::Vector3d& g, const Eigen::Vector3d& a) {
    gyro_bias_ = g;
    accel_bias_ = a;
  }
  /// A standard normal draw (Box-Muller on the generator's doubles: the same sequence with every
  /// standard library, unlike std::normal_distribution).
  double gauss() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = 0;
    do {
      u1 = std::ldexp(static_cast<double>(rng_() >> 11), -53);
    } while (u1 <= 0);
    const double u2 = std::ldexp(static_cast<double>(rng_() >> 11), -53);
    const double r = std::sqrt(-2 * std::log(u1));
    spare_ = r * std::sin(2 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2 * M_PI * u2);
  }

 private:
  std::mt19937_64 rng_;
  TruthNoise n_;
  Eigen::Vector3d gyro_bias_, accel_bias_;
  Eigen::Vector3d gnss_bias_ = Eigen::Vector3d::Zero();
  double baro_bias_ = 0;
  bool has_spare_ = false;
  double spare_ = 0;
};

}  // namespace windhover::nav::test
