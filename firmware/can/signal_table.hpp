// The one description of the project's sensor and truth frames (plant -> firmware): frame IDs,
// names and every signal's position, length, signedness, scale and unit. The encoders and
// receivers in sensor_frames.cpp use it, and tests/firmware/can/test_dbc.cpp checks docs/windhover.dbc
// against it so the two cannot drift.
//
// Every frame: classic CAN, 11-bit ID, DLC 8, Intel (little-endian) byte order.
//   byte 0      CRC-8 SAE J1850 (E2E profile 1, see e2e.hpp)
//   byte 1      bits 0..3 alive counter 0..14, bit 4 signal A clipped, bit 5 signal B clipped,
//               bits 6..7 zero
//   bytes 2..4  signal A, 24-bit two's complement (unsigned where noted)
//   bytes 5..7  signal B, 24-bit
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace windhover::can {

/// One scaled value signal of a frame (A or B).
struct ValueSignal {
  std::string_view name;          ///< e.g. "pos_x"
  std::string_view clipped_name;  ///< name of its clipped flag signal, e.g. "pos_x_clipped"
  double scale;                   ///< physical value = raw * scale [unit]
  std::string_view unit;
  bool is_signed;                 ///< false: unsigned 24-bit, taken modulo 2^24 (tick)
};

struct FrameSpec {
  std::uint16_t id;       ///< 11-bit CAN ID, also the E2E data ID
  std::string_view name;
  ValueSignal a;          ///< bytes 2..4
  ValueSignal b;          ///< bytes 5..7
  bool sitl_only;         ///< truth frames: only the SITL plant sends them
};

inline constexpr std::uint16_t kIdSensPosXy = 0x100;
inline constexpr std::uint16_t kIdSensPosZVelZ = 0x101;
inline constexpr std::uint16_t kIdSensVelXy = 0x102;
inline constexpr std::uint16_t kIdSensAccXy = 0x103;
inline constexpr std::uint16_t kIdSensAccZYaw = 0x104;
inline constexpr std::uint16_t kIdSensAttRp = 0x105;
inline constexpr std::uint16_t kIdSensRatePq = 0x106;
inline constexpr std::uint16_t kIdSensRateRTick = 0x107;
inline constexpr std::uint16_t kIdSimTruthMass = 0x1F0;
inline constexpr std::uint16_t kIdSimTruthDist = 0x1F1;
inline constexpr std::uint16_t kIdMocapPosXy = 0x110;
inline constexpr std::uint16_t kIdMocapPosZQw = 0x111;
inline constexpr std::uint16_t kIdMocapQxQy = 0x112;
inline constexpr std::uint16_t kIdMocapQzTick = 0x113;

inline constexpr std::size_t kSensorFrameCount = 8;  ///< 0x100..0x107, one snapshot
inline constexpr std::size_t kTruthFrameCount = 2;   ///< 0x1F0, 0x1F1
/// 0x110..0x113, one motion-capture sample (mocap_frames.hpp): a sensor with no standard
/// DroneCAN message, sent only by a plant whose sensor profile has motion capture.
inline constexpr std::size_t kMocapFrameCount = 4;
inline constexpr std::size_t kMocapFirstFrame = kSensorFrameCount + kTruthFrameCount;
inline constexpr std::size_t kFrameCount = kSensorFrameCount + kTruthFrameCount + kMocapFrameCount;

/// Bit positions (Intel numbering: bit 8*k + j is bit j of byte k).
inline constexpr std::uint8_t kCrcStartBit = 0;
inline constexpr std::uint8_t kCounterStartBit = 8;
inline constexpr std::uint8_t kCounterBits = 4;
inline constexpr std::uint8_t kClippedAStartBit = 12;
inline constexpr std::uint8_t kClippedBStartBit = 13;
inline constexpr std::uint8_t kSignalAStartBit = 16;
inline constexpr std::uint8_t kSignalBStartBit = 40;
inline constexpr std::uint8_t kValueBits = 24;
inline constexpr std::uint8_t kClippedAMask = 0x10;  ///< in byte 1
inline constexpr std::uint8_t kClippedBMask = 0x20;
inline constexpr std::uint8_t kReservedMask = 0xC0;

/// Frames in send order: the sensor snapshot (0x107 last), then the truth pair (0x1F1 last),
/// then the motion-capture set (0x113 last).
inline constexpr std::array<FrameSpec, kFrameCount> kFrameSpecs{{
    {kIdSensPosXy, "SENS_POS_XY",
     {"pos_x", "pos_x_clipped", 1e-4, "m", true},
     {"pos_y", "pos_y_clipped", 1e-4, "m", true}, false},
    {kIdSensPosZVelZ, "SENS_POS_Z_VEL_Z",
     {"pos_z", "pos_z_clipped", 1e-4, "m", true},
     {"vel_z", "vel_z_clipped", 1e-5, "m/s", true}, false},
    {kIdSensVelXy, "SENS_VEL_XY",
     {"vel_x", "vel_x_clipped", 1e-5, "m/s", true},
     {"vel_y", "vel_y_clipped", 1e-5, "m/s", true}, false},
    {kIdSensAccXy, "SENS_ACC_XY",
     {"acc_x", "acc_x_clipped", 1e-4, "m/s^2", true},
     {"acc_y", "acc_y_clipped", 1e-4, "m/s^2", true}, false},
    {kIdSensAccZYaw, "SENS_ACC_Z_YAW",
     {"acc_z", "acc_z_clipped", 1e-4, "m/s^2", true},
     {"yaw", "yaw_clipped", 1e-6, "rad", true}, false},
    {kIdSensAttRp, "SENS_ATT_RP",
     {"roll", "roll_clipped", 1e-6, "rad", true},
     {"pitch", "pitch_clipped", 1e-6, "rad", true}, false},
    {kIdSensRatePq, "SENS_RATE_PQ",
     {"rate_p", "rate_p_clipped", 1e-5, "rad/s", true},
     {"rate_q", "rate_q_clipped", 1e-5, "rad/s", true}, false},
    {kIdSensRateRTick, "SENS_RATE_R_TICK",
     {"rate_r", "rate_r_clipped", 1e-5, "rad/s", true},
     {"tick", "tick_clipped", 1.0, "", false}, false},
    {kIdSimTruthMass, "SIM_TRUTH_MASS",
     {"mass", "mass_clipped", 1e-6, "kg", true},
     {"dist_z", "dist_z_clipped", 1e-5, "m/s^2", true}, true},
    {kIdSimTruthDist, "SIM_TRUTH_DIST",
     {"dist_x", "dist_x_clipped", 1e-5, "m/s^2", true},
     {"dist_y", "dist_y_clipped", 1e-5, "m/s^2", true}, true},
    {kIdMocapPosXy, "MOCAP_POS_XY",
     {"mocap_pos_x", "mocap_pos_x_clipped", 1e-4, "m", true},
     {"mocap_pos_y", "mocap_pos_y_clipped", 1e-4, "m", true}, false},
    {kIdMocapPosZQw, "MOCAP_POS_Z_QW",
     {"mocap_pos_z", "mocap_pos_z_clipped", 1e-4, "m", true},
     {"mocap_qw", "mocap_qw_clipped", 1e-6, "", true}, false},
    {kIdMocapQxQy, "MOCAP_QX_QY",
     {"mocap_qx", "mocap_qx_clipped", 1e-6, "", true},
     {"mocap_qy", "mocap_qy_clipped", 1e-6, "", true}, false},
    {kIdMocapQzTick, "MOCAP_QZ_TICK",
     {"mocap_qz", "mocap_qz_clipped", 1e-6, "", true},
     {"valid_tick", "valid_tick_clipped", 1.0, "", false}, false},
}};

/// Index of a frame ID in kFrameSpecs, or kFrameCount when unknown.
constexpr std::size_t frame_index(std::uint32_t id) noexcept {
  for (std::size_t i = 0; i < kFrameCount; ++i) {
    if (kFrameSpecs[i].id == id) return i;
  }
  return kFrameCount;
}

/// One signal as a DBC SG_ line describes it.
struct SignalSpec {
  std::uint16_t frame_id;
  std::string_view name;
  std::uint8_t start_bit;  ///< Intel LSB position
  std::uint8_t length;     ///< [bits]
  bool is_signed;
  double scale;            ///< DBC factor; offset is always 0
  std::string_view unit;
};

inline constexpr std::size_t kSignalsPerFrame = 6;  ///< crc, counter, 2 flags, A, B
inline constexpr std::size_t kSignalCount = kFrameCount * kSignalsPerFrame;

constexpr std::array<SignalSpec, kSignalCount> make_signal_table() noexcept {
  std::array<SignalSpec, kSignalCount> t{};
  std::size_t n = 0;
  for (const FrameSpec& f : kFrameSpecs) {
    t[n++] = {f.id, "crc", kCrcStartBit, 8, false, 1.0, ""};
    t[n++] = {f.id, "counter", kCounterStartBit, kCounterBits, false, 1.0, ""};
    t[n++] = {f.id, f.a.clipped_name, kClippedAStartBit, 1, false, 1.0, ""};
    t[n++] = {f.id, f.b.clipped_name, kClippedBStartBit, 1, false, 1.0, ""};
    t[n++] = {f.id, f.a.name, kSignalAStartBit, kValueBits, f.a.is_signed, f.a.scale, f.a.unit};
    t[n++] = {f.id, f.b.name, kSignalBStartBit, kValueBits, f.b.is_signed, f.b.scale, f.b.unit};
  }
  return t;
}

/// Every signal of every frame, frame by frame in kFrameSpecs order.
inline constexpr std::array<SignalSpec, kSignalCount> kSignals = make_signal_table();

static_assert(frame_index(kIdSensRateRTick) == kSensorFrameCount - 1,
              "0x107 closes the sensor snapshot");
static_assert(frame_index(kIdSimTruthDist) == kMocapFirstFrame - 1, "0x1F1 closes the truth pair");
static_assert(frame_index(kIdMocapQzTick) == kFrameCount - 1, "0x113 closes the mocap set");
static_assert(kSignalBStartBit + kValueBits == 64, "signals fill the 8-byte frame");

}  // namespace windhover::can
