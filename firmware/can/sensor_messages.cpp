#include "firmware/can/sensor_messages.hpp"

#include "firmware/can/dsdl_bits.hpp"

namespace windhover::can::dronecan {
namespace {

constexpr unsigned kLen36Bits = 6;  // ceil(log2(36 + 1))

template <std::size_t N>
void put_f16(BitWriter& w, const std::array<float, N>& v) noexcept {
  for (const float x : v) w.put_float16(x);
}
template <std::size_t N>
void put_f32(BitWriter& w, const std::array<float, N>& v) noexcept {
  for (const float x : v) w.put_float32(x);
}
template <std::size_t N>
void get_f16(BitReader& r, std::array<float, N>& v) noexcept {
  for (float& x : v) x = r.get_float16();
}
template <std::size_t N>
void get_f32(BitReader& r, std::array<float, N>& v) noexcept {
  for (float& x : v) x = r.get_float32();
}

bool fits_signed(std::int64_t v, unsigned bits) noexcept {
  return v >= signed_min(bits) && v <= signed_max(bits);
}

PayloadResult finish(const BitWriter& w) noexcept {
  if (w.overflow()) return {MsgStatus::kNoRoom, 0};
  return {MsgStatus::kOk, w.byte_count()};
}

/// A tail array of float16: as many elements as the rest of the payload holds, which must be a
/// whole number of them and at most N.
template <std::size_t N>
bool get_f16_tail(BitReader& r, BoundedArray<float, N>& a) noexcept {
  const std::size_t count = r.remaining_bits() / 16u;
  if (count > N) return false;
  a.len = static_cast<std::uint8_t>(count);
  for (std::size_t i = 0; i < count; ++i) a.data[i] = r.get_float16();
  return true;
}

void put_ecef(BitWriter& w, const EcefPositionVelocity& e) noexcept {
  put_f32(w, e.velocity_xyz_mps);
  for (const std::int64_t p : e.position_xyz_mm) w.put_signed(36, p);
  w.put_void(6);
  w.put_unsigned(kLen36Bits, e.covariance.len);
  for (std::size_t i = 0; i < e.covariance.len; ++i) w.put_float16(e.covariance.data[i]);
}

bool get_ecef(BitReader& r, EcefPositionVelocity& e) noexcept {
  get_f32(r, e.velocity_xyz_mps);
  for (std::int64_t& p : e.position_xyz_mm) p = r.get_signed(36);
  r.skip(6);
  const auto n = static_cast<std::size_t>(r.get_unsigned(kLen36Bits));
  if (n > e.covariance.kCapacity) return false;
  e.covariance.len = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) e.covariance.data[i] = r.get_float16();
  return !r.overrun();
}

}  // namespace

// ---- RawIMU ------------------------------------------------------------------------------------

PayloadResult encode_payload(const RawImu& m, std::span<std::uint8_t> out) noexcept {
  if (m.covariance.len > m.covariance.kCapacity) return {MsgStatus::kBadArgument, 0};
  BitWriter w(out);
  w.put_unsigned(56, m.timestamp_usec & kTimestampMask);
  w.put_float32(m.integration_interval_s);
  put_f16(w, m.rate_gyro_latest_radps);
  put_f32(w, m.rate_gyro_integral_rad);
  put_f16(w, m.accelerometer_latest_mps2);
  put_f32(w, m.accelerometer_integral_mps);
  for (std::size_t i = 0; i < m.covariance.len; ++i) w.put_float16(m.covariance.data[i]);
  return finish(w);
}

MsgStatus decode_payload(std::span<const std::uint8_t> payload, RawImu& out) noexcept {
  if (payload.size() < kRawImuFixedBytes || payload.size() > kRawImuMaxPayload ||
      (payload.size() - kRawImuFixedBytes) % 2u != 0) {
    return MsgStatus::kBadLength;
  }
  BitReader r(payload);
  RawImu m;
  m.timestamp_usec = r.get_unsigned(56);
  m.integration_interval_s = r.get_float32();
  get_f16(r, m.rate_gyro_latest_radps);
  get_f32(r, m.rate_gyro_integral_rad);
  get_f16(r, m.accelerometer_latest_mps2);
  get_f32(r, m.accelerometer_integral_mps);
  if (!get_f16_tail(r, m.covariance) || r.overrun() || r.remaining_bits() != 0) {
    return MsgStatus::kBadLength;
  }
  out = m;
  return MsgStatus::kOk;
}

// ---- Fix2 --------------------------------------------------------------------------------------

PayloadResult encode_payload(const Fix2& m, std::span<std::uint8_t> out) noexcept {
  bool ok = m.gnss_time_standard <= 7u && fits_signed(m.longitude_deg_1e8, 37) &&
            fits_signed(m.latitude_deg_1e8, 37) && fits_signed(m.height_ellipsoid_mm, 27) &&
            fits_signed(m.height_msl_mm, 27) && m.sats_used <= 63u && m.status <= 3u &&
            m.mode <= 15u && m.sub_mode <= 63u && m.covariance.len <= m.covariance.kCapacity &&
            m.ecef_position_velocity.len <= m.ecef_position_velocity.kCapacity;
  for (std::size_t i = 0; ok && i < m.ecef_position_velocity.len; ++i) {
    const EcefPositionVelocity& e = m.ecef_position_velocity.data[i];
    for (const std::int64_t p : e.position_xyz_mm) ok = ok && fits_signed(p, 36);
    ok = ok && e.covariance.len <= e.covariance.kCapacity;
  }
  if (!ok) return {MsgStatus::kBadArgument, 0};

  BitWriter w(out);
  w.put_unsigned(56, m.timestamp_usec & kTimestampMask);
  w.put_unsigned(56, m.gnss_timestamp_usec & kTimestampMask);
  w.put_unsigned(3, m.gnss_time_standard);
  w.put_void(13);
  w.put_unsigned(8, m.num_leap_seconds);
  w.put_signed(37, m.longitude_deg_1e8);
  w.put_signed(37, m.latitude_deg_1e8);
  w.put_signed(27, m.height_ellipsoid_mm);
  w.put_signed(27, m.height_msl_mm);
  put_f32(w, m.ned_velocity_mps);
  w.put_unsigned(6, m.sats_used);
  w.put_unsigned(2, m.status);
  w.put_unsigned(4, m.mode);
  w.put_unsigned(6, m.sub_mode);
  w.put_unsigned(kLen36Bits, m.covariance.len);
  for (std::size_t i = 0; i < m.covariance.len; ++i) w.put_float16(m.covariance.data[i]);
  w.put_float16(m.pdop);
  // Tail array of ECEFPositionVelocity (at least 8 bits each): no length prefix.
  for (std::size_t i = 0; i < m.ecef_position_velocity.len; ++i) {
    put_ecef(w, m.ecef_position_velocity.data[i]);
  }
  return finish(w);
}

MsgStatus decode_payload(std::span<const std::uint8_t> payload, Fix2& out) noexcept {
  if (payload.size() < kFix2MinPayload || payload.size() > kFix2MaxPayload) {
    return MsgStatus::kBadLength;
  }
  BitReader r(payload);
  Fix2 m;
  m.timestamp_usec = r.get_unsigned(56);
  m.gnss_timestamp_usec = r.get_unsigned(56);
  m.gnss_time_standard = static_cast<std::uint8_t>(r.get_unsigned(3));
  r.skip(13);
  m.num_leap_seconds = static_cast<std::uint8_t>(r.get_unsigned(8));
  m.longitude_deg_1e8 = r.get_signed(37);
  m.latitude_deg_1e8 = r.get_signed(37);
  m.height_ellipsoid_mm = static_cast<std::int32_t>(r.get_signed(27));
  m.height_msl_mm = static_cast<std::int32_t>(r.get_signed(27));
  get_f32(r, m.ned_velocity_mps);
  m.sats_used = static_cast<std::uint8_t>(r.get_unsigned(6));
  m.status = static_cast<std::uint8_t>(r.get_unsigned(2));
  m.mode = static_cast<std::uint8_t>(r.get_unsigned(4));
  m.sub_mode = static_cast<std::uint8_t>(r.get_unsigned(6));
  const auto n = static_cast<std::size_t>(r.get_unsigned(kLen36Bits));
  if (n > m.covariance.kCapacity) return MsgStatus::kBadLength;
  m.covariance.len = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) m.covariance.data[i] = r.get_float16();
  m.pdop = r.get_float16();
  // Tail array: elements while a whole byte of payload is left (dronecan_dsdlc's rule).
  while (!r.overrun() && !r.at_end()) {
    if (m.ecef_position_velocity.len >= m.ecef_position_velocity.kCapacity) {
      return MsgStatus::kBadLength;
    }
    if (!get_ecef(r, m.ecef_position_velocity.data[m.ecef_position_velocity.len])) {
      return MsgStatus::kBadLength;
    }
    ++m.ecef_position_velocity.len;
  }
  if (r.overrun()) return MsgStatus::kBadLength;
  out = m;
  return MsgStatus::kOk;
}

// ---- StaticPressure ----------------------------------------------------------------------------

PayloadResult encode_payload(const StaticPressure& m, std::span<std::uint8_t> out) noexcept {
  BitWriter w(out);
  w.put_float32(m.static_pressure_pa);
  w.put_float16(m.static_pressure_variance_pa2);
  return finish(w);
}

MsgStatus decode_payload(std::span<const std::uint8_t> payload, StaticPressure& out) noexcept {
  if (payload.size() != kStaticPressurePayload) return MsgStatus::kBadLength;
  BitReader r(payload);
  StaticPressure m;
  m.static_pressure_pa = r.get_float32();
  m.static_pressure_variance_pa2 = r.get_float16();
  out = m;
  return MsgStatus::kOk;
}

// ---- MagneticFieldStrength2 --------------------------------------------------------------------

PayloadResult encode_payload(const MagneticFieldStrength2& m,
                             std::span<std::uint8_t> out) noexcept {
  if (m.covariance.len > m.covariance.kCapacity) return {MsgStatus::kBadArgument, 0};
  BitWriter w(out);
  w.put_unsigned(8, m.sensor_id);
  put_f16(w, m.magnetic_field_ga);
  for (std::size_t i = 0; i < m.covariance.len; ++i) w.put_float16(m.covariance.data[i]);
  return finish(w);
}

MsgStatus decode_payload(std::span<const std::uint8_t> payload,
                         MagneticFieldStrength2& out) noexcept {
  if (payload.size() < kMagFixedBytes || payload.size() > kMagMaxPayload ||
      (payload.size() - kMagFixedBytes) % 2u != 0) {
    return MsgStatus::kBadLength;
  }
  BitReader r(payload);
  MagneticFieldStrength2 m;
  m.sensor_id = static_cast<std::uint8_t>(r.get_unsigned(8));
  get_f16(r, m.magnetic_field_ga);
  if (!get_f16_tail(r, m.covariance) || r.overrun() || r.remaining_bits() != 0) {
    return MsgStatus::kBadLength;
  }
  out = m;
  return MsgStatus::kOk;
}

}  // namespace windhover::can::dronecan
