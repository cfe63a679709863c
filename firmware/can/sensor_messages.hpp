// The standard DroneCAN sensor messages of issue 22, encoded and decoded bit-exactly as their
// DSDL definitions (dronecan/DSDL, uavcan/equipment/...) lay them out:
//   uavcan.equipment.ahrs.RawIMU                  1003  47..119 B   7..18 frames
//   uavcan.equipment.gnss.Fix2                    1063  50..221 B   8..32 frames
//   uavcan.equipment.air_data.StaticPressure      1028  6 B         1 frame
//   uavcan.equipment.ahrs.MagneticFieldStrength2  1002  7..25 B     1..4 frames
// Signatures: the DSDL signatures as pydronecan computes them from those definitions, the
// same numbers as the constants of libcanard's generated headers (docs/can-protocol.md).
//
// Layout rules (DSDL v0): fields back to back (dsdl_bits.hpp); a dynamic array carries a
// length prefix of ceil(log2(max + 1)) bits, except the top-level message's last field when
// its elements are at least 8 bits wide (tail array optimisation): RawIMU's and
// MagneticFieldStrength2's covariance and Fix2's ecef_position_velocity then have no prefix,
// their length follows from the payload's. Fix2's own covariance is not its last field and
// keeps its 6-bit prefix; so does the covariance inside ECEFPositionVelocity, whose elements
// are encoded without tail optimisation (the rule of pydronecan and of dronecan_dsdlc).
//
// Encoders refuse (kBadArgument, nothing written) values that do not fit a saturated integer
// field and array lengths beyond the maximum; uavcan.Timestamp is a truncated uint56 and keeps
// its low 56 bits. float16 fields are converted as dsdl_bits.hpp says. Decoders accept only a
// payload whose length is exactly what its contents need (kBadLength otherwise) and write
// their output only on kOk.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/can/transfer.hpp"

namespace windhover::can::dronecan {

/// A DSDL dynamic array of at most N elements.
template <class T, std::size_t N>
struct BoundedArray {
  static constexpr std::size_t kCapacity = N;
  std::array<T, N> data{};
  std::uint8_t len = 0;
  friend bool operator==(const BoundedArray& a, const BoundedArray& b) noexcept {
    if (a.len != b.len) return false;
    for (std::size_t i = 0; i < a.len && i < N; ++i) {
      if (!(a.data[i] == b.data[i])) return false;
    }
    return true;
  }
};

inline constexpr std::uint64_t kTimestampMask = (std::uint64_t{1} << 56) - 1u;  ///< uint56

// ---- uavcan.equipment.ahrs.RawIMU (1003) -------------------------------------------------------

struct RawImu {
  std::uint64_t timestamp_usec = 0;                   ///< uavcan.Timestamp (uint56) [us]
  float integration_interval_s = 0.0f;                ///< float32; <= 0: no integrals
  std::array<float, 3> rate_gyro_latest_radps{};      ///< float16, body x y z
  std::array<float, 3> rate_gyro_integral_rad{};      ///< float32, delta angle
  std::array<float, 3> accelerometer_latest_mps2{};   ///< float16
  std::array<float, 3> accelerometer_integral_mps{};  ///< float32, delta velocity
  BoundedArray<float, 36> covariance{};               ///< float16[<=36], tail array
  friend bool operator==(const RawImu&, const RawImu&) = default;
};
inline constexpr std::size_t kRawImuFixedBytes = 47;
inline constexpr std::size_t kRawImuMaxPayload = kRawImuFixedBytes + 2u * 36u;  // 119
inline constexpr DataTypeSpec kRawImuType{1003, 0x8280632C40E574B5ull, kRawImuMaxPayload};

// ---- uavcan.equipment.gnss.Fix2 (1063) ---------------------------------------------------------

struct EcefPositionVelocity {
  std::array<float, 3> velocity_xyz_mps{};        ///< float32
  std::array<std::int64_t, 3> position_xyz_mm{};  ///< int36
  BoundedArray<float, 36> covariance{};           ///< float16[<=36], 6-bit length prefix
  friend bool operator==(const EcefPositionVelocity&, const EcefPositionVelocity&) = default;
};

struct Fix2 {
  std::uint64_t timestamp_usec = 0;         ///< uavcan.Timestamp (uint56) [us]
  std::uint64_t gnss_timestamp_usec = 0;    ///< uavcan.Timestamp (uint56) [us]
  std::uint8_t gnss_time_standard = 0;      ///< uint3: 0 none, 1 TAI, 2 UTC, 3 GPS
  std::uint8_t num_leap_seconds = 0;        ///< uint8, 0 unknown
  std::int64_t longitude_deg_1e8 = 0;       ///< int37 [1e-8 deg]
  std::int64_t latitude_deg_1e8 = 0;        ///< int37 [1e-8 deg]
  std::int32_t height_ellipsoid_mm = 0;     ///< int27 [mm]
  std::int32_t height_msl_mm = 0;           ///< int27 [mm]
  std::array<float, 3> ned_velocity_mps{};  ///< float32, north east down
  std::uint8_t sats_used = 0;               ///< uint6
  std::uint8_t status = 0;                  ///< uint2: 0 no fix, 1 time only, 2 2-D, 3 3-D
  std::uint8_t mode = 0;                    ///< uint4: 0 single, 1 DGPS, 2 RTK, 3 PPP
  std::uint8_t sub_mode = 0;                ///< uint6
  BoundedArray<float, 36> covariance{};     ///< float16[<=36], 6-bit length prefix
  float pdop = 0.0f;                        ///< float16
  BoundedArray<EcefPositionVelocity, 1> ecef_position_velocity{};  ///< tail array
  friend bool operator==(const Fix2&, const Fix2&) = default;
};
inline constexpr std::size_t kFix2MinPayload = 50;   // 400 bits
inline constexpr std::size_t kFix2MaxPayload = 221;  // 400 + 576 + 216 + 576 bits
inline constexpr DataTypeSpec kFix2Type{1063, 0xCA41E7000F37435Full, kFix2MaxPayload};

// ---- uavcan.equipment.air_data.StaticPressure (1028) -------------------------------------------

struct StaticPressure {
  float static_pressure_pa = 0.0f;            ///< float32 [Pa]
  float static_pressure_variance_pa2 = 0.0f;  ///< float16 [Pa^2]
  friend bool operator==(const StaticPressure&, const StaticPressure&) = default;
};
inline constexpr std::size_t kStaticPressurePayload = 6;
inline constexpr DataTypeSpec kStaticPressureType{1028, 0xCDC7C43412BDC89Aull,
                                                  kStaticPressurePayload};

// ---- uavcan.equipment.ahrs.MagneticFieldStrength2 (1002) ---------------------------------------

struct MagneticFieldStrength2 {
  std::uint8_t sensor_id = 0;
  std::array<float, 3> magnetic_field_ga{};  ///< float16, body frame [gauss]
  BoundedArray<float, 9> covariance{};       ///< float16[<=9], tail array [gauss^2]
  friend bool operator==(const MagneticFieldStrength2&, const MagneticFieldStrength2&) = default;
};
inline constexpr std::size_t kMagFixedBytes = 7;
inline constexpr std::size_t kMagMaxPayload = kMagFixedBytes + 2u * 9u;  // 25
inline constexpr DataTypeSpec kMagneticFieldStrength2Type{1002, 0xB6AC0C442430297Eull,
                                                          kMagMaxPayload};

/// The four types, for a Reassembler that takes them all.
inline constexpr std::array<DataTypeSpec, 4> kSensorDataTypes{
    kRawImuType, kFix2Type, kStaticPressureType, kMagneticFieldStrength2Type};
inline constexpr std::size_t kSensorMaxPayload = kFix2MaxPayload;

// ---- Payload codec ----------------------------------------------------------------------------

enum class MsgStatus : std::uint8_t {
  kOk,
  kBadArgument,  ///< encode: a field out of its range, an array longer than allowed
  kNoRoom,       ///< encode: out is smaller than the message's payload
  kBadLength,    ///< decode: payload length does not match its contents
};

struct PayloadResult {
  MsgStatus status = MsgStatus::kOk;
  std::size_t bytes = 0;  ///< payload bytes written (0 unless kOk)
};

PayloadResult encode_payload(const RawImu& m, std::span<std::uint8_t> out) noexcept;
PayloadResult encode_payload(const Fix2& m, std::span<std::uint8_t> out) noexcept;
PayloadResult encode_payload(const StaticPressure& m, std::span<std::uint8_t> out) noexcept;
PayloadResult encode_payload(const MagneticFieldStrength2& m, std::span<std::uint8_t> out) noexcept;

MsgStatus decode_payload(std::span<const std::uint8_t> payload, RawImu& out) noexcept;
MsgStatus decode_payload(std::span<const std::uint8_t> payload, Fix2& out) noexcept;
MsgStatus decode_payload(std::span<const std::uint8_t> payload, StaticPressure& out) noexcept;
MsgStatus decode_payload(std::span<const std::uint8_t> payload,
                         MagneticFieldStrength2& out) noexcept;

// ---- Message to frames ------------------------------------------------------------------------

template <class Msg>
struct MessageTraits;
template <>
struct MessageTraits<RawImu> {
  static constexpr const DataTypeSpec& kType = kRawImuType;
};
template <>
struct MessageTraits<Fix2> {
  static constexpr const DataTypeSpec& kType = kFix2Type;
};
template <>
struct MessageTraits<StaticPressure> {
  static constexpr const DataTypeSpec& kType = kStaticPressureType;
};
template <>
struct MessageTraits<MagneticFieldStrength2> {
  static constexpr const DataTypeSpec& kType = kMagneticFieldStrength2Type;
};

/// Frames the largest message of the type takes: the size of a caller's frame array.
template <class Msg>
inline constexpr std::size_t kMaxFrames = frames_for_payload(MessageTraits<Msg>::kType.max_payload);

/// Encodes m and cuts it into frames at the front of out; tid advances on success.
/// kBadMessage when the payload encoder refuses m; nothing is written then.
template <class Msg>
TxResult encode_frames(const Msg& m, std::uint8_t priority, std::uint8_t source_node,
                       TransferId& tid, std::span<hal::CanFrame> out) noexcept {
  std::array<std::uint8_t, MessageTraits<Msg>::kType.max_payload> payload{};
  const PayloadResult p = encode_payload(m, payload);
  if (p.status != MsgStatus::kOk) return {TxStatus::kBadMessage, 0};
  return encode_transfer(MessageTraits<Msg>::kType, priority, source_node, tid,
                         std::span<const std::uint8_t>(payload.data(), p.bytes), out);
}

/// Decodes a reassembled transfer if it is of Msg's type; false (out untouched) otherwise.
template <class Msg>
bool decode_transfer(const RxTransfer& t, Msg& out) noexcept {
  return t.data_type_id == MessageTraits<Msg>::kType.id &&
         decode_payload(t.payload, out) == MsgStatus::kOk;
}

}  // namespace windhover::can::dronecan
