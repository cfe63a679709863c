// The four DroneCAN sensor messages (firmware/can/sensor_messages.hpp): payload bytes and
// frames equal to pydronecan's (dronecan_reference.hpp), a round trip of every message at
// every array length the DSDL allows (payload codec alone and through frames and the
// reassembler), range refusals, and decoders that refuse every payload length the contents
// do not account for.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "firmware/can/dsdl_bits.hpp"
#include "firmware/can/sensor_messages.hpp"
#include "tests/firmware/can/dronecan_reference.hpp"

namespace dc = windhover::can::dronecan;
namespace ref = windhover::can::dronecan::reference;
using windhover::hal::CanFrame;

namespace {

template <class Msg>
std::vector<std::uint8_t> payload_of(const Msg& m) {
  std::array<std::uint8_t, dc::MessageTraits<Msg>::kType.max_payload> buf{};
  const dc::PayloadResult r = dc::encode_payload(m, buf);
  EXPECT_EQ(r.status, dc::MsgStatus::kOk);
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(r.bytes)};
}

template <class Msg>
void expect_vector(const Msg& m, const ref::Vector& v) {
  EXPECT_EQ(payload_of(m), ref::hex_bytes(v.payload));
  std::array<CanFrame, dc::kMaxFrames<Msg>> frames{};
  dc::TransferId tid(v.transfer_id);
  const dc::TxResult tx = dc::encode_frames(m, ref::kPriority, ref::kNode, tid, frames);
  ASSERT_EQ(tx.status, dc::TxStatus::kOk);
  ASSERT_EQ(tx.frames, v.frames.size());
  for (std::size_t i = 0; i < tx.frames; ++i) {
    EXPECT_EQ(frames[i], ref::frame(v.frames[i])) << "frame " << i << " " << v.frames[i];
  }
  Msg back;
  ASSERT_EQ(dc::decode_payload(ref::hex_bytes(v.payload), back), dc::MsgStatus::kOk);
  EXPECT_EQ(back, m);
}

/// Random values that survive their wire format unchanged (no NaN: NaN != NaN).
struct Gen {
  std::mt19937_64 rng;
  explicit Gen(std::uint64_t seed) : rng(seed) {}
  float f32() {
    for (;;) {
      const float f = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
      if (f == f) return f;
    }
  }
  float f16() {
    // Nor Inf: a float16 field saturates it to 65504 (dsdl_bits.hpp; tested there).
    for (;;) {
      const float f = dc::float16_to_float(static_cast<std::uint16_t>(rng()));
      if (f >= -65504.0f && f <= 65504.0f) return f;
    }
  }
  std::uint64_t bits(unsigned n) { return rng() & ((std::uint64_t{1} << n) - 1u); }
  std::int64_t signed_bits(unsigned n) {
    // Half the draws at the ends of the range, where sign and width mistakes show.
    switch (rng() % 4) {
      case 0:
        return dc::signed_min(n);
      case 1:
        return dc::signed_max(n);
      default:
        return static_cast<std::int64_t>(bits(n)) + dc::signed_min(n);
    }
  }
  template <std::size_t N>
  void fill16(std::array<float, N>& a) {
    for (float& x : a) x = f16();
  }
  template <std::size_t N>
  void fill32(std::array<float, N>& a) {
    for (float& x : a) x = f32();
  }
};

template <class Msg>
void round_trip_through_frames(const Msg& m, std::size_t expected_payload) {
  const std::vector<std::uint8_t> p = payload_of(m);
  ASSERT_EQ(p.size(), expected_payload);
  Msg back;
  ASSERT_EQ(dc::decode_payload(p, back), dc::MsgStatus::kOk);
  ASSERT_EQ(back, m);

  std::array<CanFrame, dc::kMaxFrames<Msg>> frames{};
  dc::TransferId tid(5);
  const dc::TxResult tx = dc::encode_frames(m, 24, 99, tid, frames);
  ASSERT_EQ(tx.status, dc::TxStatus::kOk);
  ASSERT_EQ(tx.frames, dc::frames_for_payload(expected_payload));
  dc::Reassembler<2, dc::kSensorMaxPayload> rx(dc::kSensorDataTypes);
  for (std::size_t i = 0; i < tx.frames; ++i) {
    const dc::RxOutcome o = rx.push(frames[i], 1000 + i);
    ASSERT_EQ(o,
              i + 1 == tx.frames ? dc::RxOutcome::kTransferComplete : dc::RxOutcome::kInProgress);
  }
  Msg through;
  ASSERT_TRUE(dc::decode_transfer(rx.transfer(), through));
  ASSERT_EQ(through, m);
  EXPECT_EQ(rx.transfer().source_node, 99);
  EXPECT_EQ(rx.transfer().priority, 24);
  EXPECT_EQ(rx.transfer().transfer_id, 5);
}

}  // namespace

TEST(DroneCanMessages, SignaturesAndIdsAreTheDsdlOnes) {
  // pydronecan computes these from the DSDL text; libcanard's generated headers carry the
  // same constants (uavcan.equipment.* _SIGNATURE).
  EXPECT_EQ(dc::kRawImuType.id, 1003);
  EXPECT_EQ(dc::kRawImuType.signature, 0x8280632C40E574B5ull);
  EXPECT_EQ(dc::kFix2Type.id, 1063);
  EXPECT_EQ(dc::kFix2Type.signature, 0xCA41E7000F37435Full);
  EXPECT_EQ(dc::kStaticPressureType.id, 1028);
  EXPECT_EQ(dc::kStaticPressureType.signature, 0xCDC7C43412BDC89Aull);
  EXPECT_EQ(dc::kMagneticFieldStrength2Type.id, 1002);
  EXPECT_EQ(dc::kMagneticFieldStrength2Type.signature, 0xB6AC0C442430297Eull);
}

TEST(DroneCanMessages, SizesAndFrameCounts) {
  // Bit counts of the DSDL definitions: RawIMU 376 + 16 n; Fix2 400 + 16 n (+ 216 + 16 m with
  // ECEF); StaticPressure 48; MagneticFieldStrength2 56 + 16 n.
  EXPECT_EQ(dc::kRawImuMaxPayload, 119u);
  EXPECT_EQ(dc::kMaxFrames<dc::RawImu>, 18u);
  EXPECT_EQ(dc::frames_for_payload(dc::kRawImuFixedBytes), 7u);
  EXPECT_EQ(dc::kMaxFrames<dc::Fix2>, 32u);
  EXPECT_EQ(dc::frames_for_payload(dc::kFix2MinPayload), 8u);
  EXPECT_EQ(dc::kMaxFrames<dc::StaticPressure>, 1u);
  EXPECT_EQ(dc::kMaxFrames<dc::MagneticFieldStrength2>, 4u);
  EXPECT_EQ(dc::frames_for_payload(dc::kMagFixedBytes), 1u);
}

TEST(DroneCanMessages, RawImuEqualsPydronecan) {
  expect_vector(ref::raw_imu(false), ref::kRawImu);
  expect_vector(ref::raw_imu(true), ref::kRawImuCov3);
}

TEST(DroneCanMessages, Fix2EqualsPydronecan) {
  expect_vector(ref::fix2(false), ref::kFix2);
  expect_vector(ref::fix2(true), ref::kFix2Ecef);
}

TEST(DroneCanMessages, StaticPressureEqualsPydronecan) {
  expect_vector(ref::static_pressure(), ref::kStaticPressure);
}

TEST(DroneCanMessages, MagneticFieldStrength2EqualsPydronecan) {
  expect_vector(ref::mag(false), ref::kMag);
  expect_vector(ref::mag(true), ref::kMagCov2);
}

TEST(DroneCanMessages, RawImuRoundTripAtEveryCovarianceLength) {
  Gen g(1003);
  for (std::uint8_t n = 0; n <= 36; ++n) {
    for (int rep = 0; rep < 20; ++rep) {
      dc::RawImu m;
      m.timestamp_usec = g.bits(56);
      m.integration_interval_s = g.f32();
      g.fill16(m.rate_gyro_latest_radps);
      g.fill32(m.rate_gyro_integral_rad);
      g.fill16(m.accelerometer_latest_mps2);
      g.fill32(m.accelerometer_integral_mps);
      m.covariance.len = n;
      for (std::size_t i = 0; i < n; ++i) m.covariance.data[i] = g.f16();
      round_trip_through_frames(m, dc::kRawImuFixedBytes + 2u * n);
    }
  }
}

TEST(DroneCanMessages, Fix2RoundTripAtEveryCovarianceAndEcefLength) {
  Gen g(1063);
  for (std::uint8_t n = 0; n <= 36; ++n) {
    for (int ecef = -1; ecef <= 36; ++ecef) {  // -1: no ECEF element, else its covariance length
      dc::Fix2 m;
      m.timestamp_usec = g.bits(56);
      m.gnss_timestamp_usec = g.bits(56);
      m.gnss_time_standard = static_cast<std::uint8_t>(g.bits(3));
      m.num_leap_seconds = static_cast<std::uint8_t>(g.bits(8));
      m.longitude_deg_1e8 = g.signed_bits(37);
      m.latitude_deg_1e8 = g.signed_bits(37);
      m.height_ellipsoid_mm = static_cast<std::int32_t>(g.signed_bits(27));
      m.height_msl_mm = static_cast<std::int32_t>(g.signed_bits(27));
      g.fill32(m.ned_velocity_mps);
      m.sats_used = static_cast<std::uint8_t>(g.bits(6));
      m.status = static_cast<std::uint8_t>(g.bits(2));
      m.mode = static_cast<std::uint8_t>(g.bits(4));
      m.sub_mode = static_cast<std::uint8_t>(g.bits(6));
      m.covariance.len = n;
      for (std::size_t i = 0; i < n; ++i) m.covariance.data[i] = g.f16();
      m.pdop = g.f16();
      std::size_t bits = 400u + 16u * n;
      if (ecef >= 0) {
        dc::EcefPositionVelocity& e = m.ecef_position_velocity.data[0];
        m.ecef_position_velocity.len = 1;
        g.fill32(e.velocity_xyz_mps);
        for (std::int64_t& p : e.position_xyz_mm) p = g.signed_bits(36);
        e.covariance.len = static_cast<std::uint8_t>(ecef);
        for (int i = 0; i < ecef; ++i) e.covariance.data[static_cast<std::size_t>(i)] = g.f16();
        bits += 216u + 16u * static_cast<std::size_t>(ecef);
      }
      round_trip_through_frames(m, bits / 8u);
    }
  }
}

TEST(DroneCanMessages, StaticPressureRoundTrip) {
  Gen g(1028);
  for (int rep = 0; rep < 500; ++rep) {
    round_trip_through_frames(dc::StaticPressure{g.f32(), g.f16()}, dc::kStaticPressurePayload);
  }
}

TEST(DroneCanMessages, MagneticFieldStrength2RoundTripAtEveryCovarianceLength) {
  Gen g(1002);
  for (std::uint8_t n = 0; n <= 9; ++n) {
    for (int rep = 0; rep < 50; ++rep) {
      dc::MagneticFieldStrength2 m;
      m.sensor_id = static_cast<std::uint8_t>(g.bits(8));
      g.fill16(m.magnetic_field_ga);
      m.covariance.len = n;
      for (std::size_t i = 0; i < n; ++i) m.covariance.data[i] = g.f16();
      round_trip_through_frames(m, dc::kMagFixedBytes + 2u * n);
    }
  }
}

TEST(DroneCanMessages, NaNTravelsAsNaN) {
  dc::StaticPressure m{std::bit_cast<float>(0x7FC01234u), std::bit_cast<float>(0xFFC00000u)};
  const std::vector<std::uint8_t> p = payload_of(m);
  dc::StaticPressure back;
  ASSERT_EQ(dc::decode_payload(p, back), dc::MsgStatus::kOk);
  EXPECT_EQ(std::bit_cast<std::uint32_t>(back.static_pressure_pa), 0x7FC01234u);
  // float16 NaN goes out as 0xFFFF (sign kept, 0x7FFF), which decodes to a NaN.
  EXPECT_EQ(p[4], 0xFF);
  EXPECT_EQ(p[5], 0xFF);
  EXPECT_NE(back.static_pressure_variance_pa2, back.static_pressure_variance_pa2);
}

TEST(DroneCanMessages, EncodersRefuseOutOfRangeFields) {
  std::array<std::uint8_t, dc::kFix2MaxPayload> buf{};
  const dc::Fix2 good = ref::fix2(true);
  ASSERT_EQ(dc::encode_payload(good, buf).status, dc::MsgStatus::kOk);
  auto refused = [&](auto change) {
    dc::Fix2 m = good;
    change(m);
    const dc::PayloadResult r = dc::encode_payload(m, buf);
    return r.status == dc::MsgStatus::kBadArgument && r.bytes == 0;
  };
  EXPECT_TRUE(refused([](dc::Fix2& m) { m.gnss_time_standard = 8; }));
  EXPECT_TRUE(refused([](dc::Fix2& m) { m.longitude_deg_1e8 = dc::signed_max(37) + 1; }));
  EXPECT_TRUE(refused([](dc::Fix2& m) { m.latitude_deg_1e8 = dc::signed_min(37) - 1; }));
  EXPECT_TRUE(refused([](dc::Fix2& m) { m.height_ellipsoid_mm = 1 << 26; }));
  EXPECT_TRUE(refused([](dc::Fix2& m) { m.height_msl_mm = -(1 << 26) - 1; }));
  EXPECT_TRUE(refused([](dc::Fix2& m) { m.sats_used = 64; }));
  EXPECT_TRUE(refused([](dc::Fix2& m) { m.status = 4; }));
  EXPECT_TRUE(refused([](dc::Fix2& m) { m.mode = 16; }));
  EXPECT_TRUE(refused([](dc::Fix2& m) { m.sub_mode = 64; }));
  EXPECT_TRUE(refused([](dc::Fix2& m) { m.covariance.len = 37; }));
  EXPECT_TRUE(refused([](dc::Fix2& m) { m.ecef_position_velocity.len = 2; }));
  EXPECT_TRUE(refused([](dc::Fix2& m) {
    m.ecef_position_velocity.data[0].position_xyz_mm[2] = dc::signed_max(36) + 1;
  }));
  EXPECT_TRUE(refused([](dc::Fix2& m) { m.ecef_position_velocity.data[0].covariance.len = 37; }));
  // Timestamps are truncated uint56: the high byte is dropped, not refused.
  dc::Fix2 t = good;
  t.timestamp_usec = 0xFF00000000000001ull;
  ASSERT_EQ(dc::encode_payload(t, buf).status, dc::MsgStatus::kOk);
  dc::Fix2 back;
  ASSERT_EQ(dc::decode_payload(
                std::span<const std::uint8_t>(buf.data(), dc::encode_payload(t, buf).bytes), back),
            dc::MsgStatus::kOk);
  EXPECT_EQ(back.timestamp_usec, 1u);

  dc::RawImu imu = ref::raw_imu(false);
  imu.covariance.len = 37;
  std::array<std::uint8_t, dc::kRawImuMaxPayload> ibuf{};
  EXPECT_EQ(dc::encode_payload(imu, ibuf).status, dc::MsgStatus::kBadArgument);
  dc::MagneticFieldStrength2 mag = ref::mag(false);
  mag.covariance.len = 10;
  std::array<std::uint8_t, dc::kMagMaxPayload> mbuf{};
  EXPECT_EQ(dc::encode_payload(mag, mbuf).status, dc::MsgStatus::kBadArgument);
  // Too small an output buffer.
  std::array<std::uint8_t, 46> small{};
  EXPECT_EQ(dc::encode_payload(ref::raw_imu(false), small).status, dc::MsgStatus::kNoRoom);
  // encode_frames reports a refused message and leaves the transfer ID alone.
  std::array<CanFrame, dc::kMaxFrames<dc::RawImu>> frames{};
  dc::TransferId tid(3);
  EXPECT_EQ(dc::encode_frames(imu, 16, 42, tid, frames).status, dc::TxStatus::kBadMessage);
  EXPECT_EQ(tid.value(), 3);
}

namespace {

/// Every length from 0 to max + 8 that is not valid is refused and leaves out untouched.
template <class Msg>
void expect_only_lengths(const std::vector<std::size_t>& valid, std::size_t max,
                         const Msg& sentinel) {
  std::vector<std::uint8_t> bytes(max + 8, 0);
  for (std::size_t len = 0; len <= max + 8; ++len) {
    Msg out = sentinel;
    const dc::MsgStatus s =
        dc::decode_payload(std::span<const std::uint8_t>(bytes.data(), len), out);
    const bool ok = std::find(valid.begin(), valid.end(), len) != valid.end();
    EXPECT_EQ(s == dc::MsgStatus::kOk, ok) << "length " << len;
    if (!ok) {
      EXPECT_EQ(s, dc::MsgStatus::kBadLength);
      EXPECT_EQ(out, sentinel) << "length " << len;
    }
  }
}

}  // namespace

TEST(DroneCanMessages, DecodersRefuseLengthsTheContentsDoNotExplain) {
  std::vector<std::size_t> imu;
  for (std::size_t n = 0; n <= 36; ++n) imu.push_back(47 + 2 * n);
  expect_only_lengths(imu, dc::kRawImuMaxPayload, ref::raw_imu(true));
  std::vector<std::size_t> mag;
  for (std::size_t n = 0; n <= 9; ++n) mag.push_back(7 + 2 * n);
  expect_only_lengths(mag, dc::kMagMaxPayload, ref::mag(true));
  expect_only_lengths<dc::StaticPressure>({6}, 6, ref::static_pressure());
  // Zero bytes say covariance length 0: 50 bytes without ECEF, 50 + 27 with one ECEF element
  // whose covariance length is 0 too.
  expect_only_lengths<dc::Fix2>({50, 77}, dc::kFix2MaxPayload, ref::fix2(true));
}

TEST(DroneCanMessages, Fix2DecoderRefusesBadArrayLengthsAndLeftovers) {
  std::vector<std::uint8_t> p = ref::hex_bytes(ref::kFix2Ecef.payload);
  dc::Fix2 out;
  ASSERT_EQ(dc::decode_payload(p, out), dc::MsgStatus::kOk);
  const dc::Fix2 sentinel = ref::fix2(false);
  // The covariance length prefix sits in bits 378..383: byte 47, low 6 bits... set it to 37+.
  std::vector<std::uint8_t> bad = p;
  bad[47] = static_cast<std::uint8_t>((bad[47] & 0xC0u) | 37u);
  out = sentinel;
  EXPECT_EQ(dc::decode_payload(bad, out), dc::MsgStatus::kBadLength);
  EXPECT_EQ(out, sentinel);
  // One byte more or less than the ECEF element needs.
  for (const int delta : {-1, 1, 2}) {
    std::vector<std::uint8_t> q = p;
    if (delta < 0) {
      q.pop_back();
    } else {
      q.insert(q.end(), static_cast<std::size_t>(delta), 0);
    }
    out = sentinel;
    EXPECT_EQ(dc::decode_payload(q, out), dc::MsgStatus::kBadLength) << delta;
    EXPECT_EQ(out, sentinel);
  }
  // A second ECEF element (a tail array of at most one).
  std::vector<std::uint8_t> two = p;
  two.insert(two.end(), p.begin() + 54, p.end());
  EXPECT_EQ(dc::decode_payload(two, out), dc::MsgStatus::kBadLength);
}
