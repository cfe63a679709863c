#include "firmware/app/nav_input.hpp"

#include <cmath>

#include "firmware/control/period.hpp"
#include "firmware/math/elementary.hpp"
#include "firmware/math/guarded.hpp"

namespace windhover::app {

namespace dc = can::dronecan;

namespace {
constexpr Real kDegToRad = nav::kPi / Real(180);
constexpr std::uint32_t kTickMask = can::kTickModulus - 1u;

bool finite(Real x) noexcept { return math::detail::is_finite(x); }

/// A frame of a GNSS, barometer or magnetometer message from a node (not anonymous, not a
/// service): its samples are fused only on the delayed horizon, after the command, so its
/// reassembly and decoding wait until then (NavInput::update).
bool aiding_message_frame(const hal::CanFrame& f) noexcept {
  constexpr std::uint32_t kServiceBit = 0x80u;  // DroneCAN's frame ID layout (transfer.cpp)
  if (!f.extended || f.remote || f.error || f.len < 1 || f.len > 8) return false;
  if ((f.id & kServiceBit) != 0 || (f.id & 0x7Fu) == 0) return false;
  const auto type_id = static_cast<std::uint16_t>((f.id >> 8) & 0xFFFFu);
  return type_id == dc::kFix2Type.id || type_id == dc::kStaticPressureType.id ||
         type_id == dc::kMagneticFieldStrength2Type.id;
}

nav::Quat axis_quat(int axis, Real angle_rad) noexcept {
  nav::Quat q{math::cos(Real(0.5) * angle_rad), Real(0), Real(0), Real(0)};
  q[static_cast<std::size_t>(axis) + 1u] = math::sin(Real(0.5) * angle_rad);
  return q;
}
}  // namespace

// ---- The frame convention ----------------------------------------------------------------------

std::array<Real, 3> plant_attitude_rad(const nav::Quat& q) noexcept {
  // R = Rz(pi) M with M = Ry(theta) Rx(phi) Rz(psi); Rz(pi) = diag(-1, -1, 1), so rows 0 and 1
  // of M are those of R negated. M's third column is (sin(theta) cos(phi), -sin(phi),
  // cos(theta) cos(phi)); its second row (cos(phi) sin(psi), cos(phi) cos(psi), -sin(phi)).
  const nav::Mat3 r = nav::rotation(nav::normalized(q));
  const Real phi = math::safe_asin(r[1][2]).value;
  const Real theta = nav::atan2(-r[0][2], r[2][2]);
  const Real psi = nav::atan2(-r[1][0], -r[1][1]);
  return {phi, theta, psi};
}

nav::Quat quat_of_plant_attitude(const std::array<Real, 3>& att_rad) noexcept {
  const nav::Quat half_turn{Real(0), Real(0), Real(0), Real(1)};  // Rz(pi)
  nav::Quat q = nav::multiply(half_turn, axis_quat(1, att_rad[1]));
  q = nav::multiply(q, axis_quat(0, att_rad[0]));
  q = nav::multiply(q, axis_quat(2, att_rad[2]));
  return nav::normalized(q);
}

std::array<Real, 3> plant_euler_rates_radps(const std::array<Real, 3>& att_rad,
                                            const nav::Vec3& w_b) noexcept {
  // omega_body = Rz(psi)^T (phidot, thetadot cos(phi), -thetadot sin(phi)) + psidot e_z.
  const Real cpsi = math::cos(att_rad[2]), spsi = math::sin(att_rad[2]);
  const Real cphi = math::cos(att_rad[0]), sphi = math::sin(att_rad[0]);
  const Real wx = cpsi * w_b[0] - spsi * w_b[1];
  const Real wy = spsi * w_b[0] + cpsi * w_b[1];
  // cos(phi) = 0 is a roll of 90 deg, far beyond the failsafe's tilt limit: the guard keeps the
  // division finite there.
  const Real thetadot = math::safe_div(wy, cphi, Real(0)).value;
  return {wx, thetadot, w_b[2] + thetadot * sphi};
}

Real isa_height_m(Real pressure_pa, Real reference_pa, Real reference_k) noexcept {
  constexpr Real kLapse_kpm = Real(0.0065);
  constexpr Real kExponent = Real(5.25588);
  if (!finite(pressure_pa) || !(reference_pa > Real(0)) || !(reference_k > Real(0))) return Real(NAN);
  const Real r = pressure_pa / reference_pa;
  if (!(r >= Real(0.49)) || !(r <= Real(1.19))) return Real(NAN);
  // ln r = 2 atanh(z), z = (r - 1) / (r + 1), |z| <= 0.35 here: 20 odd terms leave < 1e-19.
  const Real z = (r - Real(1)) / (r + Real(1));
  const Real z2 = z * z;
  Real term = z, sum = Real(0);
  for (int k = 0; k < 20; ++k) {
    sum += term / Real(2 * k + 1);
    term *= z2;
  }
  const Real ln_r = Real(2) * sum;
  return reference_k / kLapse_kpm * (Real(1) - math::exp(ln_r / kExponent));
}

// ---- NavInput ------------------------------------------------------------------------------------

NavInput::NavInput(const NavConfig& config) noexcept : cfg_(config) {
  ekf_cfg_.earth_field = {cfg_.earth_field_gauss[0], cfg_.earth_field_gauss[1], cfg_.earth_field_gauss[2]};
  ekf_cfg_.horizon_periods = cfg_.horizon_periods;
  ekf_cfg_.delay_compensation = cfg_.delay_compensation;
  ekf_cfg_.gnss_pos_xy_m = cfg_.gnss_pos_h_m;
  ekf_cfg_.gnss_pos_z_m = cfg_.gnss_pos_v_m;
  ekf_cfg_.gnss_vel_mps = cfg_.gnss_vel_h_mps;
  ekf_cfg_.gnss_vel_z_mps = cfg_.gnss_vel_v_mps;
  cos_lat0_ = math::cos(static_cast<Real>(cfg_.origin.latitude_deg) * kDegToRad);
  lat0_1e8_ = std::llround(cfg_.origin.latitude_deg * 1e8);
  lon0_1e8_ = std::llround(cfg_.origin.longitude_deg * 1e8);
}

bool NavInput::on_frame(const hal::ReceivedFrame& rf) noexcept {
  if (!cfg_.enabled) return false;
  if (rf.frame.extended) {
    if (aiding_message_frame(rf.frame)) {
      if (!aiding_frames_.push(rf)) ++cnt_.dropped_samples;
      return true;
    }
    const dc::RxOutcome o = rx_.push(rf);
    if (o == dc::RxOutcome::kNotWanted || o == dc::RxOutcome::kNotDroneCan ||
        o == dc::RxOutcome::kServiceFrame || o == dc::RxOutcome::kAnonymous) {
      return false;  // not a sensor message: the task counts it as foreign
    }
    if (o == dc::RxOutcome::kTransferComplete) on_transfer(rx_.transfer());
    return true;
  }
  if (mocap_rx_.on_frame(rf) == can::RxStatus::kUnknownId) return false;
  can::MocapFrameSample m;
  if (mocap_rx_.take(m)) on_mocap(m);
  return true;
}

void NavInput::on_message_frame(const hal::ReceivedFrame& rf) noexcept {
  if (rx_.push(rf) == dc::RxOutcome::kTransferComplete) on_transfer(rx_.transfer());
}

void NavInput::on_transfer(const dc::RxTransfer& t) noexcept {
  dc::RawImu imu;
  dc::Fix2 fix;
  dc::StaticPressure baro;
  dc::MagneticFieldStrength2 mag;
  bool pushed = true;
  if (dc::decode_transfer(t, imu)) {
    if (!(imu.integration_interval_s > 0.0f)) {
      ++cnt_.bad_messages;  // a RawIMU without integrals: nothing to predict with
      return;
    }
    nav::ImuDelta d;
    d.time_us = imu.timestamp_usec;
    d.dt_s = static_cast<Real>(imu.integration_interval_s);
    for (std::size_t i = 0; i < 3; ++i) {
      d.dangle_rad[i] = static_cast<Real>(imu.rate_gyro_integral_rad[i]);
      d.dvel_mps[i] = static_cast<Real>(imu.accelerometer_integral_mps[i]);
    }
    pushed = imu_.push(d);
    ++cnt_.imu;
  } else if (dc::decode_transfer(t, fix)) {
    if (fix.status < 3) return;  // no 3-D fix: nothing to fuse
    nav::GnssSample g;
    g.time_us = fix.timestamp_usec;
    // The tangent plane of firmware/can/geodetic.hpp, from the 1e-8 degree integers.
    const Real to_m = Real(1e-8) * kDegToRad * static_cast<Real>(can::kEarthRadius_m);
    g.pos_m = {static_cast<Real>(fix.longitude_deg_1e8 - lon0_1e8_) * to_m * cos_lat0_,
               static_cast<Real>(fix.latitude_deg_1e8 - lat0_1e8_) * to_m,
               static_cast<Real>(fix.height_msl_mm) * Real(1e-3) - static_cast<Real>(cfg_.origin.height_m)};
    g.vel_mps = {static_cast<Real>(fix.ned_velocity_mps[1]), static_cast<Real>(fix.ned_velocity_mps[0]),
                 -static_cast<Real>(fix.ned_velocity_mps[2])};
    pushed = gnss_.push(g);
    ++cnt_.gnss;
  } else if (dc::decode_transfer(t, baro)) {
    const Real h = isa_height_m(static_cast<Real>(baro.static_pressure_pa), cfg_.baro_reference_pa,
                                cfg_.baro_reference_k);
    if (!finite(h)) {
      ++cnt_.bad_messages;
      return;
    }
    pushed = baro_.push(h);
    ++cnt_.baro;
  } else if (dc::decode_transfer(t, mag)) {
    pushed = mag_.push({static_cast<Real>(mag.magnetic_field_ga[0]),
                        static_cast<Real>(mag.magnetic_field_ga[1]),
                        static_cast<Real>(mag.magnetic_field_ga[2])});
    ++cnt_.mag;
  } else {
    ++cnt_.bad_messages;
    return;
  }
  if (!pushed) ++cnt_.dropped_samples;
}

void NavInput::on_mocap(const can::MocapFrameSample& m) noexcept {
  // The time of validity is widened in fuse_buffered(), against the newest IMU time.
  nav::MocapSample s;
  s.time_us = m.valid_tick;
  s.pos_m = {static_cast<Real>(m.pos_m[0]), static_cast<Real>(m.pos_m[1]), static_cast<Real>(m.pos_m[2])};
  s.att = {static_cast<Real>(m.quat_wxyz[0]), static_cast<Real>(m.quat_wxyz[1]),
           static_cast<Real>(m.quat_wxyz[2]), static_cast<Real>(m.quat_wxyz[3])};
  if (!mocap_.push(s)) ++cnt_.dropped_samples;
  ++cnt_.mocap;
}

bool NavInput::start(const nav::ImuDelta& first) noexcept {
  const auto interval_us = static_cast<std::uint64_t>(first.dt_s * Real(1e6) + Real(0.5));
  nav::EkfInit in;
  in.time_us = first.time_us > interval_us ? first.time_us - interval_us : 0u;
  in.att = quat_of_plant_attitude(cfg_.init_att_rad);
  in.pos_m = {cfg_.init_pos_m[0], cfg_.init_pos_m[1], cfg_.init_pos_m[2]};
  in.att_sigma_rad = cfg_.init_att_sigma_rad;
  in.pos_sigma_m = cfg_.init_pos_sigma_m;
  in.vel_sigma_mps = cfg_.init_vel_sigma_mps;
  initialised_ = ekf_.init(ekf_cfg_, in);
  if (!initialised_) ++cnt_.init_failures;
  return initialised_;
}

void NavInput::fuse_buffered() noexcept {
  const std::uint64_t now_tick = last_imu_us_ / control::kTs_us;
  for (; !mocap_.empty(); mocap_.pop()) {
    nav::MocapSample s = mocap_.front();
    const std::uint64_t age = (now_tick - s.time_us) & kTickMask;  // valid_tick, mod 2^24
    if (age > now_tick) continue;
    s.time_us = (now_tick - age) * control::kTs_us;
    if (!ekf_.fuse_mocap(s)) ++cnt_.refused_samples;
  }
  for (; !gnss_.empty(); gnss_.pop()) {
    if (!ekf_.fuse_gnss(gnss_.front())) ++cnt_.refused_samples;
  }
  // StaticPressure and MagneticFieldStrength2 carry no timestamp: valid when received.
  for (; !baro_.empty(); baro_.pop()) {
    if (!ekf_.fuse_baro({last_imu_us_, baro_.front()})) ++cnt_.refused_samples;
  }
  for (; !mag_.empty(); mag_.pop()) {
    if (!ekf_.fuse_mag({last_imu_us_, mag_.front()})) ++cnt_.refused_samples;
  }
}

bool NavInput::take(can::SensorSample& out) noexcept {
  degraded_ = false;
  if (!cfg_.enabled) return false;
  bool advanced = false;
  for (; !imu_.empty(); imu_.pop()) {
    const nav::ImuDelta d = imu_.front();
    if (!initialised_ && !start(d)) continue;
    if (ekf_.predict_output(d)) {
      advanced = true;
      last_imu_us_ = d.time_us;
      last_dt_s_ = d.dt_s;
    } else {
      ++cnt_.refused_imu;
    }
  }
  if (!advanced && initialised_ && last_imu_us_ > 0) {
    // This period's RawIMU was lost: predict with the last interval (age-bounded in the EKF,
    // kImuLost beyond it), so one lost transfer is not a lost tick.
    const auto interval_us = static_cast<std::uint64_t>(last_dt_s_ * Real(1e6) + Real(0.5));
    if (ekf_.hold_imu(last_imu_us_ + interval_us)) {
      advanced = true;
      last_imu_us_ += interval_us;
      ++cnt_.held_imu;
    }
  }
  if (!initialised_) {
    mocap_.clear();
    gnss_.clear();
    baro_.clear();
    mag_.clear();
    return false;
  }
  fuse_buffered();  // after the prediction: no time of validity is ahead of the EKF's
  health_flags_ = ekf_.health().flags;
  if (!advanced) return false;
  if (unfit(health_flags_)) {
    ++cnt_.unhealthy_ticks;
    return false;
  }
  degraded_ = (health_flags_ & kHoldFlags) != 0;
  if (degraded_) ++cnt_.degraded_ticks;
  out = sample_of(ekf_.state());
  return true;
}

void NavInput::update() noexcept {
  // The tick's aiding messages, now that the command is out. Queued before the EKF's update, as
  // take() would have queued them: the same samples at the same times of validity, the same
  // now and horizon, so the same fusion, bit for bit (an immediate refusal, counted in the
  // health flags, shows one tick later).
  if (!aiding_frames_.empty()) hal::enter_stage(probe_, hal::Stage::kNavAidingDecode);
  for (; !aiding_frames_.empty(); aiding_frames_.pop()) on_message_frame(aiding_frames_.front());
  if (!initialised_) {
    gnss_.clear();
    baro_.clear();
    mag_.clear();
    return;
  }
  fuse_buffered();
  ekf_.update();
}

can::SensorSample NavInput::sample_of(const nav::NavState& s) const noexcept {
  can::SensorSample out;
  const std::array<Real, 3> att = plant_attitude_rad(s.att);
  const std::array<Real, 3> rates = plant_euler_rates_radps(att, s.rate_radps);
  // The period's mean acceleration: the mean specific force rotated with the attitude at the
  // middle of the interval, plus gravity.
  const Real dt = last_dt_s_;
  const nav::Quat q_mid = nav::multiply(s.att, nav::quat_exp(nav::scale(s.rate_radps, Real(-0.5) * dt)));
  nav::Vec3 acc = nav::mul(nav::rotation(q_mid), s.specific_force_mps2);
  acc[2] -= ekf_cfg_.gravity_mps2;
  for (std::size_t i = 0; i < 3; ++i) {
    out.pos_m[i] = static_cast<double>(s.pos_m[i]);
    out.vel_mps[i] = static_cast<double>(s.vel_mps[i]);
    out.acc_mps2[i] = static_cast<double>(acc[i]);
    out.att_rad[i] = static_cast<double>(att[i]);
    out.rate_radps[i] = static_cast<double>(rates[i]);
  }
  out.tick = static_cast<std::uint32_t>((s.time_us / control::kTs_us) & kTickMask);
  return out;
}

}  // namespace windhover::app
