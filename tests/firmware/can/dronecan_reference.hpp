// Reference messages and their bytes as pydronecan (github.com/dronecan/pydronecan, commit
// 08cda37, with dronecan/DSDL at b4653c7) encodes them: the output of
// tests/firmware/can/dronecan_vectors.py, which builds the same messages field by field.
// Priority 16, source node 42 throughout; frames in candump notation ID#DATA.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "firmware/can/sensor_messages.hpp"
#include "hal/can_frame.hpp"

namespace windhover::can::dronecan::reference {

inline std::vector<std::uint8_t> hex_bytes(std::string_view hex) {
  std::vector<std::uint8_t> out;
  auto nib = [](char c) { return static_cast<std::uint8_t>(c <= '9' ? c - '0' : c - 'A' + 10); };
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>((nib(hex[i]) << 4) | nib(hex[i + 1])));
  }
  return out;
}

/// "1003EB2A#687DBC9A78563483" -> an extended frame.
inline hal::CanFrame frame(std::string_view text) {
  const std::size_t hash = text.find('#');
  hal::CanFrame f;
  f.extended = true;
  const std::vector<std::uint8_t> id = hex_bytes(text.substr(0, hash));
  for (const std::uint8_t b : id) f.id = (f.id << 8) | b;
  const std::vector<std::uint8_t> data = hex_bytes(text.substr(hash + 1));
  f.len = static_cast<std::uint8_t>(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) f.data[i] = data[i];
  return f;
}

struct Vector {
  std::string_view payload;
  std::vector<std::string_view> frames;
  std::uint8_t transfer_id;
};

inline RawImu raw_imu(bool with_covariance) {
  RawImu m;
  m.timestamp_usec = 0x123456789ABCull;
  m.integration_interval_s = 0.01f;
  m.rate_gyro_latest_radps = {0.5f, -0.25f, 1.0f};
  m.rate_gyro_integral_rad = {0.005f, -0.0025f, 0.01f};
  m.accelerometer_latest_mps2 = {0.125f, -2.0f, -9.75f};
  m.accelerometer_integral_mps = {0.00125f, -0.02f, -0.0975f};
  if (with_covariance) {
    m.covariance.len = 3;
    m.covariance.data[0] = 1.0f;
    m.covariance.data[1] = 0.5f;
    m.covariance.data[2] = -0.25f;
  }
  return m;
}

inline const Vector kRawImu{
    "BC9A78563412000AD7233C003800B4003C0AD7A33B0AD723BB0AD7233C003000C0E0C80AD7A33A0AD7A3BC14AEC7"
    "BD",
    {"1003EB2A#687DBC9A78563483", "1003EB2A#12000AD7233C0023", "1003EB2A#3800B4003C0AD703",
     "1003EB2A#A33B0AD723BB0A23", "1003EB2A#D7233C003000C003", "1003EB2A#E0C80AD7A33A0A23",
     "1003EB2A#D7A3BC14AEC7BD43"},
    3};
inline const Vector kRawImuCov3{
    "BC9A78563412000AD7233C003800B4003C0AD7A33B0AD723BB0AD7233C003000C0E0C80AD7A33A0AD7A3BC14AEC7"
    "BD003C003800B4",
    {"1003EB2A#B01CBC9A78563484", "1003EB2A#12000AD7233C0024", "1003EB2A#3800B4003C0AD704",
     "1003EB2A#A33B0AD723BB0A24", "1003EB2A#D7233C003000C004", "1003EB2A#E0C80AD7A33A0A24",
     "1003EB2A#D7A3BC14AEC7BD04", "1003EB2A#003C003800B464"},
    4};

inline Fix2 fix2(bool with_ecef) {
  Fix2 m;
  m.timestamp_usec = 1000000;
  m.gnss_timestamp_usec = 0xABCDEF012345ull;
  m.gnss_time_standard = 3;
  m.num_leap_seconds = 18;
  m.longitude_deg_1e8 = -12245678901;
  m.latitude_deg_1e8 = 4512345678;
  m.height_ellipsoid_mm = 123456;
  m.height_msl_mm = -7890;
  m.ned_velocity_mps = {1.5f, -0.25f, 0.125f};
  m.sats_used = 17;
  m.status = 3;
  m.mode = 2;
  m.sub_mode = 1;
  m.covariance.len = 2;
  m.covariance.data[0] = 0.25f;
  m.covariance.data[1] = 0.5f;
  m.pdop = 1.5f;
  if (with_ecef) {
    EcefPositionVelocity e;
    e.velocity_xyz_mps = {1.0f, -2.0f, 3.0f};
    e.position_xyz_mm = {4510000000, -30000000000, 34359738367};
    e.covariance.len = 1;
    e.covariance.data[0] = 2.0f;
    m.ecef_position_velocity.len = 1;
    m.ecef_position_velocity.data[0] = e;
  }
  return m;
}

inline const Vector kFix2{
    "40420F00000000452301EFCDAB00600012CBC41926EA7777A06050388041770FFF0000C03F000080BE0000003E47"
    "204200340038003E",
    {"1004272A#124140420F00009F", "1004272A#0000452301EFCD3F", "1004272A#AB00600012CBC41F",
     "1004272A#1926EA7777A0603F", "1004272A#50388041770FFF1F", "1004272A#0000C03F0000803F",
     "1004272A#BE0000003E47201F", "1004272A#4200340038003E7F"},
    31};
inline const Vector kFix2Ecef{
    "40420F00000000452301EFCDAB00600012CBC41926EA7777A06050388041770FFF0000C03F000080BE0000003E47"
    "204200340038003E0000803F000000C0000040408023D10C10054DC039FFFFFFFF70010040",
    {"1004272A#17B540420F000080", "1004272A#0000452301EFCD20", "1004272A#AB00600012CBC400",
     "1004272A#1926EA7777A06020", "1004272A#50388041770FFF00", "1004272A#0000C03F00008020",
     "1004272A#BE0000003E472000", "1004272A#4200340038003E20", "1004272A#0000803F00000000",
     "1004272A#C000004040802320", "1004272A#D10C10054DC03900", "1004272A#FFFFFFFF70010020",
     "1004272A#4040"},
    0};

inline StaticPressure static_pressure() { return {101325.0f, 2.5f}; }
inline const Vector kStaticPressure{"80E6C5470041", {"1004042A#80E6C5470041C7"}, 7};

inline MagneticFieldStrength2 mag(bool with_covariance) {
  MagneticFieldStrength2 m;
  m.sensor_id = 2;
  m.magnetic_field_ga = {0.25f, -0.5f, 0.375f};
  if (with_covariance) {
    m.covariance.len = 2;
    m.covariance.data[0] = 0.0625f;
    m.covariance.data[1] = -0.001953125f;
  }
  return m;
}
inline const Vector kMag{"02003400B80036", {"1003EA2A#02003400B80036C9"}, 9};
inline const Vector kMagCov2{
    "02003400B80036002C0098", {"1003EA2A#571602003400B88A", "1003EA2A#0036002C00986A"}, 10};

inline constexpr std::uint8_t kPriority = 16;
inline constexpr std::uint8_t kNode = 42;

}  // namespace windhover::can::dronecan::reference
