// The flight task's input on real sensors (issue 22): the DroneCAN sensor messages and the
// mocap frames in, nav::Ekf in the middle, and out the state the controller flies on, in the
// snapshot's form and conventions, so that the rest of the task (the tick guard, the cascade,
// the estimators' learning) is the same on ideal and on real sensors.
//
// The frames, settled here (docs/estimator.md, "In the flight task"). The plant's body frame is
// R(phi, theta, psi) = Rz(pi) Ry(theta) Rx(phi) Rz(psi) (body -> world, docs/model.md "Frames"):
// the IMU's deltas and the mocap quaternion are in it, so the EKF's quaternion is that R and
// its position and velocity are the plant's world X Y Z. The adapter turns the EKF's state into
// what the controller knows from the snapshot:
//   angles   phi = asin(R[1][2]),  theta = atan2(-R[0][2], R[2][2]),  psi = atan2(-R[1][0], -R[1][1])
//   rates    w = Rz(psi) omega_body:  phidot = w_x,  thetadot = w_y / cos(phi),
//            psidot = w_z + w_y tan(phi)            (the plant's state keeps Euler rates)
//   accel    R_mid f + g, the period's mean specific force f (bias removed) rotated with the
//            attitude at the middle of the interval: the snapshot's mean acceleration over the period
//
// Per tick: on_frame() for every received frame (RawIMU and mocap transfers reassembled, samples
// buffered; the frames of Fix2, StaticPressure and MagneticFieldStrength2 kept as they are);
// take() before the command: the cheap Ekf::predict_output for each new IMU interval, then the
// buffered samples handed to the EKF at their times of validity, and the state as a sample;
// update() after the command: the kept frames reassembled and their samples handed to the EKF
// (they are fused on the delayed horizon, never before the command: docs/timing.md, "The EKF's
// stages"), then the EKF's horizon, fusion and covariance. No heap, fixed sizes.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/app/nav_config.hpp"
#include "firmware/can/mocap_frames.hpp"
#include "firmware/can/sensor_frames.hpp"
#include "firmware/can/sensor_messages.hpp"
#include "firmware/can/transfer.hpp"
#include "firmware/nav/ekf.hpp"
#include "firmware/nav/fixed_queue.hpp"
#include "hal/can_port.hpp"
#include "hal/stage_probe.hpp"

namespace windhover::app {

// ---- The frame convention (free functions, tested on their own) -------------------------------

/// The plant's (phi, theta, psi) of a body -> world quaternion in the plant's body frame.
[[nodiscard]] std::array<Real, 3> plant_attitude_rad(const nav::Quat& q) noexcept;
/// The body -> world quaternion of the plant's (phi, theta, psi) (the inverse).
[[nodiscard]] nav::Quat quat_of_plant_attitude(const std::array<Real, 3>& att_rad) noexcept;
/// The plant's Euler rates (phidot, thetadot, psidot) of a body rate at attitude att_rad.
[[nodiscard]] std::array<Real, 3> plant_euler_rates_radps(const std::array<Real, 3>& att_rad,
                                                          const nav::Vec3& body_rate_radps) noexcept;
/// ISA barometric height [m] of a static pressure, relative to the reference pressure and
/// temperature (the inverse of the plant's P = P0 (1 - 0.0065 h / T0)^5.25588); NaN outside
/// 50 .. 120 kPa relative to P0 = 101325 Pa (ln through a series, exp through the firmware's).
[[nodiscard]] Real isa_height_m(Real pressure_pa, Real reference_pa, Real reference_k) noexcept;

/// The EKF's health flags (nav::HealthFlag) in three classes (docs/failsafe.md, the failsafe's
/// triggers):
/// - unfit: not initialised, attitude not aligned, covariance blown up, a non-finite value. The
///   estimate is not to be flown on: the tick gives the guard no sample (its prediction, hold
///   and motor stop).
/// - hold: the position source is lost (no GNSS or mocap fused for 2 s) or refused by its gate.
///   The estimate still holds its attitude and, for a while, its velocity from the IMU (and the
///   barometer): the sample flies and the failsafe holds (degraded()), a controlled descent
///   that needs no position.
/// - the others, the barometer or the magnetometer refused by its gate: the filter flies on
///   without a redundant sensor (height from GNSS, heading from the gyro and GNSS velocity);
///   reported (health_flags()), the flight goes on.
/// Two or more sensors refused at once are unfit too: independent sensors do not fail together,
/// so the common cause is the filter's own prediction, i.e. the IMU (a stuck gyro axis tumbles
/// the estimate within a second; docs/faults.md "Faults of the sensors").
inline constexpr std::uint32_t kUnfitFlags =
    nav::kNotInitialised | nav::kNotAligned | nav::kCovarianceBlowup | nav::kNumerical;
inline constexpr std::uint32_t kHoldFlags = nav::kPositionTimeout | nav::kRejectingGnss | nav::kRejectingMocap;
inline constexpr std::uint32_t kRejectingFlags =
    nav::kRejectingGnss | nav::kRejectingMocap | nav::kRejectingBaro | nav::kRejectingMag;
/// The estimate is not to be flown on (the unfit class above).
[[nodiscard]] constexpr bool unfit(std::uint32_t flags) noexcept {
  const std::uint32_t r = flags & kRejectingFlags;
  return (flags & kUnfitFlags) != 0 || (r & (r - 1u)) != 0;  // r has two bits or more
}

struct NavInputCounters {
  std::uint32_t imu = 0, gnss = 0, mocap = 0, baro = 0, mag = 0;  ///< samples decoded
  std::uint32_t bad_messages = 0;      ///< transfers of the accepted types that failed to decode
  std::uint32_t dropped_samples = 0;   ///< a buffer full (more than a tick's worth arrived)
  std::uint32_t refused_imu = 0;       ///< intervals the EKF refused
  std::uint32_t held_imu = 0;          ///< ticks without a RawIMU, predicted with the last interval
  std::uint32_t refused_samples = 0;   ///< aiding samples the EKF refused at once (counted there too)
  std::uint32_t unhealthy_ticks = 0;   ///< ticks the EKF's health withheld the state from the controller
  std::uint32_t degraded_ticks = 0;    ///< ticks flown on a degraded estimate (a kHoldFlags flag, none of kUnfitFlags)
  std::uint32_t init_failures = 0;
};

class NavInput {
 public:
  explicit NavInput(const NavConfig& config) noexcept;
  NavInput(const NavInput&) = delete;
  NavInput& operator=(const NavInput&) = delete;

  [[nodiscard]] bool enabled() const noexcept { return cfg_.enabled; }
  /// One received frame; true when it was a sensor message or mocap frame (consumed here).
  bool on_frame(const hal::ReceivedFrame& rf) noexcept;
  /// Before the command: the EKF brought to the newest IMU interval and its state as a snapshot
  /// (plant conventions; tick = the IMU interval's end in control periods). false: nothing to fly
  /// on this tick (no IMU interval yet, no new interval, or the EKF unhealthy), which the tick
  /// guard treats as missing data (its hold and motor stop).
  bool take(can::SensorSample& out) noexcept;
  /// After the command: the tick's GNSS, barometer and magnetometer messages reassembled and
  /// queued at their times of validity, then the EKF's delayed horizon, fusion and covariance
  /// (Ekf::update).
  void update() noexcept;
  /// Timing hook: nav_aiding_decode and the EKF's stages after the command
  /// (Ekf::set_stage_probe); the flight task enters nav_predict_output around take().
  void set_stage_probe(hal::StageProbe* probe) noexcept {
    probe_ = probe;
    ekf_.set_stage_probe(probe);
  }
  /// The last take() gave a sample from an EKF that reports one of kHoldFlags (its position
  /// source lost or refused): the failsafe is to hold.
  [[nodiscard]] bool degraded() const noexcept { return degraded_; }
  /// The flags of the last take()'s EKF (0: healthy).
  [[nodiscard]] std::uint32_t health_flags() const noexcept { return health_flags_; }

  [[nodiscard]] const nav::Ekf& ekf() const noexcept { return ekf_; }
  [[nodiscard]] bool initialised() const noexcept { return initialised_; }
  [[nodiscard]] const NavInputCounters& counters() const noexcept { return cnt_; }
  [[nodiscard]] const can::dronecan::RxCounters& transfer_counters() const noexcept { return rx_.counters(); }
  [[nodiscard]] const can::RxCounters& mocap_counters() const noexcept { return mocap_rx_.counters(); }

 private:
  static constexpr std::size_t kBuffer = 4;  ///< samples of one kind between two ticks
  /// Aiding messages' frames of one tick (the image's SLCAN ring delivers at most 32 a tick).
  static constexpr std::size_t kAidingFrames = 32;
  void on_message_frame(const hal::ReceivedFrame& rf) noexcept;
  void on_transfer(const can::dronecan::RxTransfer& t) noexcept;
  void on_mocap(const can::MocapFrameSample& m) noexcept;
  bool start(const nav::ImuDelta& first) noexcept;
  void fuse_buffered() noexcept;
  can::SensorSample sample_of(const nav::NavState& s) const noexcept;

  NavConfig cfg_;
  nav::EkfConfig ekf_cfg_{};
  nav::Ekf ekf_{};
  can::dronecan::Reassembler<4, can::dronecan::kSensorMaxPayload> rx_{can::dronecan::kSensorDataTypes};
  can::MocapReceiver mocap_rx_{};
  Real cos_lat0_ = Real(1);
  std::int64_t lat0_1e8_ = 0, lon0_1e8_ = 0;
  bool initialised_ = false;
  std::uint64_t last_imu_us_ = 0;  ///< end of the newest interval taken (for mocap's valid_tick)
  Real last_dt_s_ = Real(0);        ///< its length
  nav::FixedQueue<nav::ImuDelta, kBuffer> imu_{};
  nav::FixedQueue<nav::GnssSample, kBuffer> gnss_{};
  nav::FixedQueue<nav::MocapSample, kBuffer> mocap_{};
  nav::FixedQueue<hal::ReceivedFrame, kAidingFrames> aiding_frames_{};  ///< reassembled in update()
  nav::FixedQueue<Real, kBuffer> baro_{};        ///< heights, valid at the tick they came in
  nav::FixedQueue<nav::Vec3, kBuffer> mag_{};    ///< fields, valid at the tick they came in
  bool degraded_ = false;
  std::uint32_t health_flags_ = 0;
  NavInputCounters cnt_{};
  hal::StageProbe* probe_ = nullptr;
};

}  // namespace windhover::app
