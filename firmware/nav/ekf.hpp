// The onboard state estimator: an error-state extended Kalman filter on a delayed time horizon.
//
// Nominal state: attitude quaternion (body to world), velocity and position in the world frame
// (z up, as the plant's X Y Z), gyro bias, accelerometer bias, barometer bias. Error state (16):
// attitude error in the body frame (true q = q_est (x) exp(dtheta)), velocity, position, the
// three biases. Predicted once per control period from the IMU's delta-angle and delta-velocity;
// every measurement is fused as scalar updates in Joseph form, at its time of validity, on a
// horizon delayed by the largest sensor latency, and an output predictor brings the estimate to
// the current time through a fixed FIFO of the IMU deltas (the structure of PX4's EKF2; the
// scalar Joseph updates and covariance clamps of Crazyflie's kalman_core). docs/estimator.md
// gives the equations, the noise, the horizon and the costs.
//
// Fixed sizes, no heap, no exceptions, the project's Real and elementary functions; the same
// code on the host and the Cortex-M7 image.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/math/real.hpp"
#include "firmware/nav/fixed_queue.hpp"
#include "firmware/nav/nav_math.hpp"
#include "hal/stage_probe.hpp"

namespace windhover::nav {

/// Error-state layout: index of each block's first component.
inline constexpr int kAtt = 0;        ///< attitude error, body frame [rad]
inline constexpr int kVel = 3;        ///< velocity, world [m/s]
inline constexpr int kPos = 6;        ///< position, world [m]
inline constexpr int kGyroBias = 9;   ///< [rad/s]
inline constexpr int kAccelBias = 12; ///< [m/s^2]
inline constexpr int kBaroBias = 15;  ///< [m]
inline constexpr int kStates = 16;
/// Longest delayed horizon, in IMU periods (32 x 10 ms: the 120 ms of a GNSS receiver with room).
inline constexpr int kMaxHorizonPeriods = 32;

using Covariance = std::array<std::array<Real, kStates>, kStates>;
using StateVector = std::array<Real, kStates>;

/// One IMU integration interval, ending at time_us (DroneCAN RawIMU's integrals).
struct ImuDelta {
  std::uint64_t time_us = 0;  ///< end of the interval
  Real dt_s = Real(0);        ///< integration interval
  Vec3 dangle_rad{};          ///< integral of the body rate over the interval
  Vec3 dvel_mps{};            ///< integral of the specific force (body) over the interval
  /// A lost interval replaced by the last one received (Ekf::hold_imu): predicted with the
  /// extra process noise of EkfConfig::held_imu_*, held_age periods after the last real one.
  bool held = false;
  std::uint32_t held_age = 0;
};

struct GnssSample {
  std::uint64_t time_us = 0;  ///< time of validity
  Vec3 pos_m{};               ///< world frame
  Vec3 vel_mps{};
};
struct MocapSample {
  std::uint64_t time_us = 0;  ///< time of validity
  Vec3 pos_m{};
  Quat att{Real(1), Real(0), Real(0), Real(0)};  ///< body to world
};
struct BaroSample {
  std::uint64_t time_us = 0;
  Real height_m = Real(0);  ///< barometric height, z up, with the baro bias in it
};
struct MagSample {
  std::uint64_t time_us = 0;
  Vec3 field_body{};  ///< magnetic field in the body frame [the unit of EkfConfig::earth_field]
};

struct EkfConfig {
  // IMU noise (process noise): white-noise densities and bias random walks. Defaults: PX4's
  // Gazebo IMU densities and the ADIS16448 random walks (issue 22).
  Real gyro_noise_radps_rthz = Real(8.727e-4);
  Real accel_noise_mps2_rthz = Real(6.37e-3);
  Real gyro_bias_walk_radps2_rthz = Real(3.88e-5);
  Real accel_bias_walk_mps3_rthz = Real(6e-3);
  Real baro_bias_walk_mps_rthz = Real(2e-3);
  Real gravity_mps2 = Real(9.81);  ///< as the plant (sitl/airframe.hpp)

  // Measurement noise (1 sigma).
  Real gnss_pos_xy_m = Real(0.3);
  Real gnss_pos_z_m = Real(0.5);
  Real gnss_vel_mps = Real(0.1);    ///< horizontal (and vertical unless set below)
  Real gnss_vel_z_mps = Real(0.1);
  Real mocap_pos_m = Real(0.002);
  Real mocap_att_rad = Real(0.005);
  Real baro_m = Real(0.1);
  Real mag_field = Real(0.01);
  Vec3 earth_field{Real(0.21), Real(0), Real(-0.43)};  ///< world frame [gauss]

  // Innovation gates [sigma of the innovation]: a sample any of whose components exceeds its
  // gate is rejected whole (5 sigma: the default of EKF2's GNSS gates).
  Real gnss_gate_sigma = Real(5);
  Real mocap_gate_sigma = Real(5);
  Real baro_gate_sigma = Real(5);
  Real mag_gate_sigma = Real(5);

  /// The delayed horizon in IMU periods: at least the largest latency of a fused sensor
  /// divided by the period (120 ms GNSS at 10 ms: 12).
  int horizon_periods = 12;
  /// false: fuse every measurement on arrival as if it were valid now (no horizon), for the
  /// comparison of docs/estimator.md.
  bool delay_compensation = true;

  // Numerical hygiene: bounds of the covariance diagonal (Crazyflie clamps to [1e-6, 100]).
  Real max_variance = Real(100);
  Real min_variance = Real(1e-12);

  // Health thresholds.
  std::uint64_t position_timeout_us = 2'000'000;  ///< no position fused for longer: flag
  std::uint32_t rejection_limit = 10;             ///< consecutive rejections of one sensor: flag
  Real max_tilt_sigma_rad = Real(0.1);            ///< attitude not aligned above this
  Real max_pos_sigma_m = Real(10);                ///< covariance blowing up above this

  // A sustained run of gate rejections of a position sensor ends in a reset of the states it
  // measures to the measurement (EKF2 resets position and velocity to GNSS after a timeout):
  // after this many consecutive rejected samples (0: never). GNSS: 25 samples (5 s at 5 Hz);
  // mocap: 15 samples (150 ms at 100 Hz, before the tick guard's 250 ms hold).
  std::uint32_t gnss_reset_rejections = 25;
  std::uint32_t mocap_reset_rejections = 15;
  /// Mocap measures no velocity: at its reset the velocity keeps its value but its covariance
  /// is reset to this sigma, so that the next samples correct it (its error is what walked the
  /// position out of the gate).
  Real mocap_reset_vel_sigma_mps = Real(1);

  // Lost IMU intervals (a RawIMU transfer that never arrived): predicted with the last interval
  // received, at most this many in a row before kImuLost (20 x 10 ms), with extra process noise
  // for what the vehicle may have done meanwhile: a specific-force and a rate change of these
  // sizes (1 sigma) per period since the last interval received, so the n-th held interval in a
  // row adds (n sigma dt)^2.
  std::uint32_t max_held_imu_periods = 20;
  Real held_imu_accel_sigma_mps2 = Real(2);
  Real held_imu_rate_sigma_radps = Real(0.5);
};

/// The initial estimate and its uncertainty (1 sigma per axis).
struct EkfInit {
  std::uint64_t time_us = 0;
  Quat att{Real(1), Real(0), Real(0), Real(0)};
  Vec3 vel_mps{};
  Vec3 pos_m{};
  Real att_sigma_rad = Real(0.1);
  Real vel_sigma_mps = Real(1);
  Real pos_sigma_m = Real(1);
  Real gyro_bias_sigma_radps = Real(0.0175);    ///< 1 deg/s
  Real accel_bias_sigma_mps2 = Real(0.3);
  Real baro_bias_sigma_m = Real(2);
};

/// The estimate at the current time (the output predictor's).
struct NavState {
  std::uint64_t time_us = 0;  ///< end of the last IMU interval
  Vec3 pos_m{};
  Vec3 vel_mps{};
  Quat att{Real(1), Real(0), Real(0), Real(0)};
  Real roll_rad = Real(0), pitch_rad = Real(0), yaw_rad = Real(0);  ///< Z-Y-X (nav_math.hpp)
  Vec3 rate_radps{};          ///< body rates of the last IMU interval, bias removed
  Vec3 specific_force_mps2{}; ///< body frame, last IMU interval, bias removed
  Vec3 gyro_bias_radps{};
  Vec3 accel_bias_mps2{};
  Real baro_bias_m = Real(0);
};

/// The nominal state the filter keeps on its (delayed) horizon.
struct Nominal {
  Quat att{Real(1), Real(0), Real(0), Real(0)};
  Vec3 vel_mps{};
  Vec3 pos_m{};
  Vec3 gyro_bias_radps{};
  Vec3 accel_bias_mps2{};
  Real baro_bias_m = Real(0);
};

enum class Sensor : int { gnss = 0, mocap = 1, baro = 2, mag = 3 };
inline constexpr int kSensors = 4;

struct SensorCounters {
  std::uint32_t received = 0;
  std::uint32_t fused = 0;
  std::uint32_t rejected_gate = 0;   ///< innovation outside the gate
  std::uint32_t rejected_late = 0;   ///< time of validity already behind the horizon
  std::uint32_t rejected_input = 0;  ///< non-finite, from the future, or the buffer full
  std::uint32_t consecutive_rejections = 0;
  std::uint32_t resets = 0;          ///< states reset to the measurement after a run of rejections
  Real last_test_ratio = Real(0);    ///< largest (innovation / its sigma)^2 / gate^2 of the last sample
};

/// The innovations of a sensor's last gated sample, before its update: measurement minus
/// prediction and the prior innovation variance H P H^T + R, per component (GNSS: p x y z,
/// v x y z; mocap: p x y z, attitude x y z; baro: 1; mag: 3) [SI units, squared].
struct Innovation {
  std::uint64_t time_us = 0;  ///< time of validity
  int n = 0;
  std::array<Real, 6> value{};
  std::array<Real, 6> variance{};
};

struct EkfCounters {
  std::uint32_t predictions = 0;     ///< covariance propagations on the horizon
  std::uint32_t bad_imu = 0;         ///< IMU deltas refused (non-finite, dt out of range, time not increasing)
  std::uint32_t variance_clamps = 0; ///< diagonal entries brought back into their bounds
  std::uint32_t held_imu = 0;        ///< lost intervals predicted with the last one (hold_imu)
  std::uint32_t longest_hold = 0;    ///< the longest run of them
  std::array<SensorCounters, kSensors> sensor{};
};

/// Health flags for the flight task's failsafe (bits of EkfHealth::flags).
enum HealthFlag : std::uint32_t {
  kNotInitialised = 1u << 0,
  kNotAligned = 1u << 1,        ///< tilt sigma above max_tilt_sigma_rad
  kPositionTimeout = 1u << 2,   ///< no position (GNSS or mocap) fused for position_timeout_us
  kRejectingGnss = 1u << 3,     ///< rejection_limit consecutive rejections of the sensor
  kRejectingMocap = 1u << 4,
  kRejectingBaro = 1u << 5,
  kRejectingMag = 1u << 6,
  kCovarianceBlowup = 1u << 7,  ///< position sigma above max_pos_sigma_m, or a variance at max
  kNumerical = 1u << 8,         ///< a non-finite value reached the state (latched until init)
  kImuLost = 1u << 9,           ///< more than max_held_imu_periods intervals in a row held
};

struct EkfHealth {
  std::uint32_t flags = kNotInitialised;
  [[nodiscard]] bool healthy() const noexcept { return flags == 0; }
};

class Ekf {
 public:
  /// Resets everything to `init`. false (and the filter left uninitialised) when the
  /// configuration is unusable: non-positive noise, horizon outside [0, kMaxHorizonPeriods].
  bool init(const EkfConfig& config, const EkfInit& init) noexcept;

  /// One IMU interval: predict_output() then update(). false when the delta is refused
  /// (counted in bad_imu; nothing changed).
  bool predict(const ImuDelta& imu) noexcept;
  /// The part the command needs: queues the interval and brings the output one nominal step
  /// forward (state() is then the present's). Runs a pending update() first.
  bool predict_output(const ImuDelta& imu) noexcept;
  /// The part that may run after the command: advances the delayed horizon by the oldest queued
  /// interval (covariance included), fuses the measurements valid at the new horizon time and
  /// replays the output from it. Does nothing unless predict_output() queued an interval.
  void update() noexcept;
  /// A lost IMU interval ending at time_us: predict_output() with the last interval received
  /// (its delta angle and velocity, marked held). Beyond max_held_imu_periods in a row the
  /// prediction goes on and kImuLost is raised until a real interval arrives. false when
  /// there is no interval to hold yet or time_us does not advance.
  bool hold_imu(std::uint64_t time_us) noexcept;

  /// Queue a measurement for fusion at its time of validity (or, without delay compensation,
  /// fuse it now). false when it is refused at once (counted; the state is unchanged).
  bool fuse_gnss(const GnssSample& s) noexcept;
  bool fuse_mocap(const MocapSample& s) noexcept;
  bool fuse_baro(const BaroSample& s) noexcept;
  bool fuse_mag(const MagSample& s) noexcept;

  [[nodiscard]] const NavState& state() const noexcept { return out_; }
  /// Variances of the error state on the horizon (kAtt... order) [SI units squared].
  [[nodiscard]] StateVector covariance_diag() const noexcept;
  [[nodiscard]] const Covariance& covariance() const noexcept { return P_; }
  /// The nominal state on the delayed horizon and its time (for consistency tests).
  [[nodiscard]] const Nominal& horizon_state() const noexcept { return x_; }
  [[nodiscard]] std::uint64_t horizon_time_us() const noexcept { return horizon_time_us_; }
  [[nodiscard]] EkfHealth health() const noexcept;
  [[nodiscard]] const EkfCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const Innovation& innovation(Sensor s) const noexcept {
    return innovations_[static_cast<std::size_t>(s)];
  }
  [[nodiscard]] const EkfConfig& config() const noexcept { return cfg_; }
  /// Timing hook (windhover-wcet): update() enters the nav_predict, nav_fuse_* and nav_output
  /// stages (hal/stage_probe.hpp); null (the default) costs one test per boundary. init() keeps it.
  void set_stage_probe(hal::StageProbe* probe) noexcept { probe_ = probe; }

 private:
  /// A scalar measurement row with at most three non-zero entries.
  struct Row {
    int n = 0;
    std::array<int, 3> idx{};
    std::array<Real, 3> val{};
  };

  void propagate(const ImuDelta& imu) noexcept;
  /// One scalar Joseph-form update and its injection into the nominal state.
  void scalar_update(const Row& h, Real innovation, Real variance) noexcept;
  [[nodiscard]] Real innovation_variance(const Row& h, Real variance) const noexcept;
  /// Adds dx to the nominal state (the attitude as q (x) exp(dtheta)).
  void inject(const StateVector& dx) noexcept;
  /// The covariance's reset about the corrected attitude, once per measurement.
  void reset_attitude_error() noexcept;
  void hygiene() noexcept;

  void fuse_gnss_now(const GnssSample& s) noexcept;
  void fuse_mocap_now(const MocapSample& s) noexcept;
  void fuse_baro_now(const BaroSample& s) noexcept;
  void fuse_mag_now(const MagSample& s) noexcept;
  /// Counts a sample's gate verdict; true when it passed.
  bool gate(Sensor s, Real worst_ratio) noexcept;
  /// After a rejection: whether the run of rejections calls for a reset to the measurement.
  [[nodiscard]] bool reset_due(Sensor s, std::uint32_t limit) const noexcept;
  /// The states a sample measures set to it, their covariance rows and columns to the
  /// measurement's variance alone (counted in resets).
  void reset_to_gnss(const GnssSample& s) noexcept;
  void reset_to_mocap(const MocapSample& s, const Quat& q_meas) noexcept;
  /// Zeroes row and column i of P and sets P[i][i] = variance.
  void reset_state_variance(int i, Real variance) noexcept;
  /// Fuses every queued sample the horizon has reached; true when any was processed.
  bool fuse_due() noexcept;
  /// After a fusion: hygiene() and the output's replay.
  void finish_fusion() noexcept;
  /// out_x_ <- the horizon's state replayed through the queued intervals; then write_output().
  void update_output() noexcept;
  void write_output() noexcept;
  /// Refuses a sample at once: non-finite, from the future, or already behind the horizon.
  bool admit(Sensor s, std::uint64_t time_us, bool finite) noexcept;

  EkfConfig cfg_{};
  bool initialised_ = false;
  bool numerical_fault_ = false;
  bool variance_at_max_ = false;
  Nominal x_{};
  Covariance P_{};
  std::uint64_t horizon_time_us_ = 0;
  std::uint64_t now_us_ = 0;
  std::uint64_t last_position_us_ = 0;
  Real last_dt_s_ = Real(0.01);
  Vec3 pending_reset_rad_{};  ///< attitude corrections of the measurement being fused
  ImuDelta last_imu_{};  ///< the newest interval: the output's rates and specific force
  Covariance work_a_{};  ///< propagation workspace (F P, then its transpose)
  Covariance work_b_{};

  FixedQueue<ImuDelta, kMaxHorizonPeriods + 1> imu_{};
  FixedQueue<GnssSample, 4> gnss_{};
  FixedQueue<MocapSample, kMaxHorizonPeriods + 4> mocap_{};
  FixedQueue<BaroSample, kMaxHorizonPeriods + 4> baro_{};
  FixedQueue<MagSample, kMaxHorizonPeriods + 4> mag_{};

  Nominal out_x_{};  ///< the output predictor's nominal state (the present)
  NavState out_{};
  bool update_pending_ = false;
  bool have_imu_ = false;          ///< a real interval was received since init
  std::uint32_t held_run_ = 0;     ///< lost intervals held in a row
  EkfCounters counters_{};
  std::array<Innovation, kSensors> innovations_{};
  hal::StageProbe* probe_ = nullptr;
};

}  // namespace windhover::nav
