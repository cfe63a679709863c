#include "sitl/sensor_node.hpp"

#include <cmath>

#include "firmware/can/mocap_frames.hpp"
#include "firmware/can/sensor_messages.hpp"

namespace windhover::sitl {

namespace {
constexpr double kDegPerRad = 180.0 / can::kPiGeodetic;

std::uint64_t to_us(double t_s) noexcept {
  return t_s <= 0.0 ? 0u : static_cast<std::uint64_t>(std::llround(t_s * 1e6));
}
std::array<float, 3> to_float(const std::array<double, 3>& v) noexcept {
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}
}  // namespace

Geodetic to_geodetic(const std::array<double, 3>& pos_m, const can::GeodeticOrigin& o) noexcept {
  const double lat0_rad = o.latitude_deg / kDegPerRad;
  Geodetic g;
  g.latitude_deg = o.latitude_deg + pos_m[1] / can::kEarthRadius_m * kDegPerRad;
  g.longitude_deg = o.longitude_deg + pos_m[0] / (can::kEarthRadius_m * std::cos(lat0_rad)) * kDegPerRad;
  g.height_m = o.height_m + pos_m[2];
  return g;
}

template <class Msg>
void SensorPublisher::send_message(const Msg& m, std::uint8_t priority,
                                   can::dronecan::TransferId& tid, hal::CanPort& port,
                                   std::uint64_t& sent) noexcept {
  std::array<hal::CanFrame, can::dronecan::kMaxFrames<Msg>> frames{};
  const can::dronecan::TxResult r =
      can::dronecan::encode_frames(m, priority, cfg_.node_id, tid, frames);
  if (r.status != can::dronecan::TxStatus::kOk) {
    ++cnt_.encode_failures;
    return;
  }
  for (std::size_t i = 0; i < r.frames; ++i) {
    if (port.send(frames[i]) != hal::SendStatus::kOk) ++cnt_.send_failures;
  }
  cnt_.frames += r.frames;
  ++sent;
}

void SensorPublisher::publish(const SensorOutput& out, hal::CanPort& port) noexcept {
  namespace dc = can::dronecan;
  if (out.imu.fresh) {
    dc::RawImu m;
    m.timestamp_usec = to_us(out.imu.t_valid_s) & dc::kTimestampMask;
    m.integration_interval_s = static_cast<float>(out.imu.interval_s);
    m.rate_gyro_integral_rad = to_float(out.imu.delta_angle_rad);
    m.accelerometer_integral_mps = to_float(out.imu.delta_velocity_mps);
    if (out.imu.interval_s > 0.0) {
      // "latest" samples: the period's means (float16 on the wire; the firmware uses the integrals).
      for (std::size_t i = 0; i < 3; ++i) {
        m.rate_gyro_latest_radps[i] = static_cast<float>(out.imu.delta_angle_rad[i] / out.imu.interval_s);
        m.accelerometer_latest_mps2[i] =
            static_cast<float>(out.imu.delta_velocity_mps[i] / out.imu.interval_s);
      }
    }
    send_message(m, cfg_.imu_priority, imu_tid_, port, cnt_.imu);
  }
  if (out.mocap.fresh) {
    can::MocapFrameSample s;
    s.pos_m = out.mocap.pos_m;
    s.quat_wxyz = out.mocap.quat_wxyz;
    // Latencies are whole periods (check_sensor_params): the time of validity is a tick.
    const std::uint64_t tick = to_us(out.mocap.t_valid_s / cfg_.period_s) / 1'000'000u;
    s.valid_tick = static_cast<std::uint32_t>(tick % can::kTickModulus);
    std::array<hal::CanFrame, can::kMocapFrameCount> frames;
    cnt_.clipped_fields += can::encode_mocap_frames(s, mocap_counter_, frames);
    mocap_counter_.advance();
    for (const hal::CanFrame& f : frames) {
      if (port.send(f) != hal::SendStatus::kOk) ++cnt_.send_failures;
    }
    cnt_.frames += frames.size();
    ++cnt_.mocap;
  }
  if (out.gnss.fresh) {
    dc::Fix2 m;
    m.timestamp_usec = to_us(out.gnss.t_valid_s) & dc::kTimestampMask;  // the fix's time of validity
    m.gnss_timestamp_usec = m.timestamp_usec;
    m.gnss_time_standard = 0;  // none: the bus time is the SITL's
    const Geodetic g = to_geodetic(out.gnss.pos_m, cfg_.origin);
    m.latitude_deg_1e8 = std::llround(g.latitude_deg * 1e8);
    m.longitude_deg_1e8 = std::llround(g.longitude_deg * 1e8);
    m.height_ellipsoid_mm = static_cast<std::int32_t>(std::lround(g.height_m * 1e3));
    m.height_msl_mm = m.height_ellipsoid_mm;
    // World X east, Y north, Z up -> north, east, down.
    m.ned_velocity_mps = {static_cast<float>(out.gnss.vel_mps[1]), static_cast<float>(out.gnss.vel_mps[0]),
                          static_cast<float>(-out.gnss.vel_mps[2])};
    m.sats_used = 10;
    m.status = 3;  // 3-D fix
    m.mode = 0;    // single point
    m.pdop = 1.0f;
    send_message(m, cfg_.gnss_priority, gnss_tid_, port, cnt_.gnss);
  }
  if (out.baro.fresh) {
    dc::StaticPressure m;
    m.static_pressure_pa = static_cast<float>(out.baro.pressure_pa);
    m.static_pressure_variance_pa2 = 1.0f;
    send_message(m, cfg_.baro_priority, baro_tid_, port, cnt_.baro);
  }
  if (out.mag.fresh) {
    dc::MagneticFieldStrength2 m;
    m.magnetic_field_ga = to_float(out.mag.field_gauss);
    send_message(m, cfg_.mag_priority, mag_tid_, port, cnt_.mag);
  }
}

}  // namespace windhover::sitl
