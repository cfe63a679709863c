// Sensor and truth frames: layout, round trip, saturation at the 24-bit limits, and the E2E
// receivers (bad CRC, repeated and wrong-sequence counters, wrap, incomplete snapshots).
#include "firmware/can/sensor_frames.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

using namespace windhover::can;
using windhover::hal::CanFrame;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

SensorSample make_sample(double k) {
  SensorSample s;
  s.pos_m = {1.2345 * k, -20.0 * k, 20.5 * k};
  s.vel_mps = {0.5 * k, -3.25 * k, 1.0e-3 * k};
  s.acc_mps2 = {-0.981 * k, 2.5 * k, -9.80665 * k};
  s.att_rad = {0.1 * k, -0.2 * k, 3.14159 * k};
  s.rate_radps = {1.5 * k, -2.5 * k, 0.75 * k};
  s.tick = 1234567;
  return s;
}

std::array<CanFrame, kSensorFrameCount> encode(const SensorSample& s, std::uint8_t counter) {
  std::array<CanFrame, kSensorFrameCount> f{};
  encode_sensor_frames(s, AliveCounter(counter), f);
  return f;
}

void feed(SensorReceiver& rx, const std::array<CanFrame, kSensorFrameCount>& frames) {
  for (const CanFrame& f : frames) rx.on_frame(f);
}

void expect_close(const SensorSample& a, const SensorSample& b) {
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.pos_m[i], b.pos_m[i], 0.5e-4 + 1e-12);
    EXPECT_NEAR(a.vel_mps[i], b.vel_mps[i], 0.5e-5 + 1e-12);
    EXPECT_NEAR(a.acc_mps2[i], b.acc_mps2[i], 0.5e-4 + 1e-12);
    EXPECT_NEAR(a.att_rad[i], b.att_rad[i], 0.5e-6 + 1e-12);
    EXPECT_NEAR(a.rate_radps[i], b.rate_radps[i], 0.5e-5 + 1e-12);
  }
  EXPECT_EQ(a.tick % kTickModulus, b.tick);
}

}  // namespace

TEST(SensorFrames, LayoutOfOneFrame) {
  const CanFrame f = make_e2e_frame(0x100, AliveCounter(3), 0x000001u, 0xFFFFFFu, false, false);
  EXPECT_EQ(f.id, 0x100u);
  EXPECT_FALSE(f.extended);
  ASSERT_EQ(f.len, 8);
  const std::array<std::uint8_t, 8> expected{0x75, 0x03, 0x01, 0x00, 0x00, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(f.data, expected);
  const CanFrame g = make_e2e_frame(0x1F1, AliveCounter(14), 0x123456u, 0x800000u, true, true);
  EXPECT_EQ(g.data[1], 0x3E);
  EXPECT_EQ(g.data[2], 0x56);
  EXPECT_EQ(g.data[3], 0x34);
  EXPECT_EQ(g.data[4], 0x12);
  EXPECT_EQ(g.data[7], 0x80);
  EXPECT_EQ(g.data[0], e2e_crc(0x1F1, g.data));
}

TEST(SensorFrames, EncoderOrderAndSharedCounter) {
  const auto f = encode(make_sample(1.0), 9);
  for (std::size_t i = 0; i < kSensorFrameCount; ++i) {
    EXPECT_EQ(f[i].id, 0x100u + i);
    EXPECT_EQ(f[i].len, 8);
    EXPECT_EQ(f[i].data[1] & 0x0F, 9);
    EXPECT_EQ(f[i].data[0], e2e_crc(static_cast<std::uint16_t>(f[i].id), f[i].data));
  }
}

TEST(SensorFrames, RoundTripWithinHalfAStep) {
  std::mt19937 rng(12345);  // fixed seed: replayable
  std::uniform_real_distribution<double> k(-1.0, 1.0);
  SensorReceiver rx;
  AliveCounter c;
  for (int n = 0; n < 500; ++n) {
    SensorSample s = make_sample(k(rng));
    s.tick = static_cast<std::uint32_t>(n) * 40000u;  // passes 2^24: sent modulo 2^24
    std::array<CanFrame, kSensorFrameCount> f{};
    ASSERT_EQ(encode_sensor_frames(s, c, f), 0u);
    c.advance();
    feed(rx, f);
    SensorSample back;
    ASSERT_TRUE(rx.take(back)) << "n=" << n;
    expect_close(s, back);
    EXPECT_FALSE(rx.take(back)) << "a snapshot is yielded once";
  }
  EXPECT_EQ(rx.counters().snapshots, 500u);
  EXPECT_EQ(rx.counters().ok, 4000u);
  EXPECT_EQ(rx.counters().lost, 0u);
}

TEST(SensorFrames, Signed24ValueLimits) {
  // pos_x, scale 1e-4: raw range [-8388608, 8388607] = [-838.8608, 838.8607] m.
  const double scale = 1e-4;
  struct Case { double value; std::int32_t raw; bool clipped; };
  const Case cases[] = {
      {838.8606, 8388606, false},   {838.8607, 8388607, false},  {838.8608, 8388607, true},
      {-838.8607, -8388607, false}, {-838.8608, -8388608, false}, {-838.8609, -8388608, true},
      {kInf, 8388607, true},        {-kInf, -8388608, true},      {kNan, 0, true},
      {1e300, 8388607, true},
  };
  for (const Case& c : cases) {
    const auto e = encode_signed24(c.value, scale);
    EXPECT_EQ(e.value, static_cast<std::uint32_t>(c.raw) & 0xFFFFFFu) << c.value;
    EXPECT_EQ(e.intervened, c.clipped) << c.value;
    EXPECT_DOUBLE_EQ(decode_signed24(e.value, scale), c.raw * scale) << c.value;
  }
}

TEST(SensorFrames, SaturationSetsClippedFlagsEndToEnd) {
  SensorSample s = make_sample(0.0);
  s.pos_m[0] = 838.8607;   // at the limit: not clipped
  s.pos_m[1] = -838.8609;  // beyond: clipped
  s.vel_mps[2] = kNan;     // 0x101 B: clipped, sent as 0
  s.att_rad[2] = kInf;     // 0x104 B (yaw, 1e-6): clipped to 8.388607
  s.rate_radps[2] = -kInf; // 0x107 A: clipped
  std::array<CanFrame, kSensorFrameCount> f{};
  EXPECT_EQ(encode_sensor_frames(s, AliveCounter(0), f), 4u);
  EXPECT_EQ(f[0].data[1] & 0x30, 0x20);
  EXPECT_EQ(f[1].data[1] & 0x30, 0x20);
  EXPECT_EQ(f[2].data[1] & 0x30, 0x00);
  EXPECT_EQ(f[4].data[1] & 0x30, 0x20);
  EXPECT_EQ(f[7].data[1] & 0x30, 0x10);
  SensorReceiver rx;
  feed(rx, f);
  SensorSample back;
  std::uint16_t mask = 0;
  ASSERT_TRUE(rx.take(back, mask));
  EXPECT_EQ(mask, (1u << 1) | (1u << 3) | (1u << 9) | (1u << 14));
  EXPECT_EQ(rx.counters().sender_clipped, 4u);
  EXPECT_DOUBLE_EQ(back.pos_m[0], 838.8607);
  EXPECT_DOUBLE_EQ(back.pos_m[1], -838.8608);
  EXPECT_DOUBLE_EQ(back.vel_mps[2], 0.0);
  EXPECT_DOUBLE_EQ(back.att_rad[2], 8388607 * 1e-6);
  EXPECT_DOUBLE_EQ(back.rate_radps[2], -8388608 * 1e-5);
}

TEST(SensorFrames, TickIsModulo2To24) {
  SensorSample s = make_sample(0.0);
  s.tick = 0xFFFFFFFFu;
  SensorReceiver rx;
  feed(rx, encode(s, 0));
  SensorSample back;
  ASSERT_TRUE(rx.take(back));
  EXPECT_EQ(back.tick, 0xFFFFFFu);
}

TEST(SensorReceiverTest, RejectsEveryBitFlip) {
  const auto good = encode(make_sample(0.3), 5);
  for (std::size_t frame = 0; frame < kSensorFrameCount; ++frame) {
    for (std::size_t byte = 0; byte < 8; ++byte) {
      for (unsigned bit = 0; bit < 8; ++bit) {
        SensorReceiver rx;
        auto frames = good;
        frames[frame].data[byte] = static_cast<std::uint8_t>(frames[frame].data[byte] ^ (1u << bit));
        for (std::size_t i = 0; i < kSensorFrameCount; ++i) {
          const RxStatus st = rx.on_frame(frames[i]);
          if (i == frame) {
            // CRC-8 with poly 0x1D detects every single-bit error in a frame this short.
            ASSERT_EQ(st, RxStatus::kBadCrc) << frame << " " << byte << " " << bit;
          } else {
            ASSERT_TRUE(accepted(st));
          }
        }
        SensorSample out;
        EXPECT_FALSE(rx.take(out));
        EXPECT_EQ(rx.counters().bad_crc, 1u);
        EXPECT_EQ(rx.counters().incomplete_snapshot, 1u);
      }
    }
  }
}

TEST(SensorReceiverTest, RejectsRepeatedCounter) {
  SensorReceiver rx;
  const auto f = encode(make_sample(0.1), 4);
  feed(rx, f);
  SensorSample out;
  ASSERT_TRUE(rx.take(out));
  for (const CanFrame& fr : f) EXPECT_EQ(rx.on_frame(fr), RxStatus::kRepeated);
  EXPECT_FALSE(rx.take(out));
  EXPECT_EQ(rx.counters().repeated, 8u);
  // A stale single frame is rejected, the rest of a fresh set still completes.
  auto next = encode(make_sample(0.2), 5);
  for (std::size_t i = 0; i < kSensorFrameCount; ++i) {
    if (i == 2) {
      EXPECT_EQ(rx.on_frame(f[2]), RxStatus::kRepeated);
    }
    EXPECT_EQ(rx.on_frame(next[i]), RxStatus::kOk);
  }
  EXPECT_TRUE(rx.take(out));
}

TEST(SensorReceiverTest, SomeLostThenWrongSequenceThenResync) {
  SensorReceiver rx;  // max_delta 2
  SensorSample out;
  feed(rx, encode(make_sample(0.1), 0));
  ASSERT_TRUE(rx.take(out));
  // One snapshot lost: delta 2, accepted, 1 frame lost per ID.
  auto f = encode(make_sample(0.2), 2);
  for (const CanFrame& fr : f) EXPECT_EQ(rx.on_frame(fr), RxStatus::kOkSomeLost);
  ASSERT_TRUE(rx.take(out));
  EXPECT_EQ(rx.counters().lost, 8u);
  // Delta 3 > max_delta: wrong sequence, rejected, nothing delivered.
  f = encode(make_sample(0.3), 5);
  for (const CanFrame& fr : f) EXPECT_EQ(rx.on_frame(fr), RxStatus::kWrongSequence);
  EXPECT_FALSE(rx.take(out));
  EXPECT_EQ(rx.counters().wrong_sequence, 8u);
  // Resynchronised: the next snapshot is OK.
  f = encode(make_sample(0.4), 6);
  for (const CanFrame& fr : f) EXPECT_EQ(rx.on_frame(fr), RxStatus::kOk);
  EXPECT_TRUE(rx.take(out));
}

TEST(SensorReceiverTest, MaxDeltaIsAConstructorParameter) {
  SensorReceiver lockstep(1);
  SensorSample out;
  feed(lockstep, encode(make_sample(0.1), 0));
  ASSERT_TRUE(lockstep.take(out));
  feed(lockstep, encode(make_sample(0.1), 2));
  EXPECT_FALSE(lockstep.take(out));
  EXPECT_EQ(lockstep.counters().wrong_sequence, 8u);
  SensorReceiver tolerant(5);
  feed(tolerant, encode(make_sample(0.1), 0));
  feed(tolerant, encode(make_sample(0.1), 5));
  EXPECT_EQ(tolerant.counters().lost, 32u);
  EXPECT_TRUE(tolerant.take(out));
}

TEST(SensorReceiverTest, CounterWrapsFourteenToZero) {
  SensorReceiver rx;
  SensorSample out;
  for (int n = 0; n < 40; ++n) {
    const auto c = static_cast<std::uint8_t>(n % 15);
    const auto f = encode(make_sample(0.01 * n), c);
    for (const CanFrame& fr : f) {
      const RxStatus st = rx.on_frame(fr);
      EXPECT_EQ(st, n == 0 ? RxStatus::kOkFirst : RxStatus::kOk) << n;
    }
    ASSERT_TRUE(rx.take(out)) << n;
  }
  EXPECT_EQ(rx.counters().snapshots, 40u);
  EXPECT_EQ(rx.counters().lost + rx.counters().wrong_sequence + rx.counters().repeated, 0u);
}

TEST(SensorReceiverTest, IncompleteSnapshotIsNotDelivered) {
  for (std::size_t missing = 0; missing < kSensorFrameCount; ++missing) {
    SensorReceiver rx;
    const auto f = encode(make_sample(0.5), 3);
    for (std::size_t i = 0; i < kSensorFrameCount; ++i) {
      if (i != missing) rx.on_frame(f[i]);
    }
    SensorSample out;
    EXPECT_FALSE(rx.take(out)) << "missing 0x" << std::hex << 0x100 + missing;
    EXPECT_EQ(rx.counters().incomplete_snapshot, missing == 7 ? 0u : 1u);
    // The next full snapshot (some lost for the missing ID only) is delivered.
    feed(rx, encode(make_sample(0.6), 4));
    EXPECT_TRUE(rx.take(out));
  }
}

TEST(SensorReceiverTest, MixedCountersInOneSetAreIncomplete) {
  SensorReceiver rx;
  SensorSample out;
  auto a = encode(make_sample(0.1), 3);
  auto b = encode(make_sample(0.2), 4);
  // 0x100..0x103 from set 3, then 0x104..0x107 from set 4: never a full set with counter 4.
  for (std::size_t i = 0; i < 4; ++i) rx.on_frame(a[i]);
  for (std::size_t i = 4; i < 8; ++i) rx.on_frame(b[i]);
  EXPECT_FALSE(rx.take(out));
  // Dropped twice: set 3 when set 4 began, then set 4 when 0x107 closed it incomplete.
  EXPECT_EQ(rx.counters().incomplete_snapshot, 2u);
}

TEST(SensorReceiverTest, RejectsBadDlcUnknownIdsAndMalformed) {
  SensorReceiver rx;
  auto f = encode(make_sample(0.1), 1);
  CanFrame short_frame = f[0];
  short_frame.len = 7;
  EXPECT_EQ(rx.on_frame(short_frame), RxStatus::kBadDlc);
  CanFrame other = f[0];
  other.id = 0x200;
  EXPECT_EQ(rx.on_frame(other), RxStatus::kUnknownId);
  CanFrame ext = f[0];
  ext.extended = true;
  EXPECT_EQ(rx.on_frame(ext), RxStatus::kUnknownId);
  CanFrame rtr = f[0];
  rtr.remote = true;
  EXPECT_EQ(rx.on_frame(rtr), RxStatus::kUnknownId);
  // A truth frame is not part of the sensor stream.
  std::array<CanFrame, kTruthFrameCount> t{};
  encode_truth_frames(TruthSample{}, AliveCounter(0), t);
  EXPECT_EQ(rx.on_frame(t[0]), RxStatus::kUnknownId);
  // Counter 15 and reserved bits, under a valid CRC.
  CanFrame c15 = f[0];
  c15.data[1] = 0x0F;
  c15.data[0] = e2e_crc(0x100, c15.data);
  EXPECT_EQ(rx.on_frame(c15), RxStatus::kMalformed);
  CanFrame reserved = f[0];
  reserved.data[1] = static_cast<std::uint8_t>(reserved.data[1] | 0x40);
  reserved.data[0] = e2e_crc(0x100, reserved.data);
  EXPECT_EQ(rx.on_frame(reserved), RxStatus::kMalformed);
  EXPECT_EQ(rx.counters().bad_dlc, 1u);
  EXPECT_EQ(rx.counters().unknown_id, 4u);
  EXPECT_EQ(rx.counters().malformed, 2u);
  EXPECT_EQ(rx.counters().ok, 0u);
  feed(rx, f);
  SensorSample out;
  EXPECT_TRUE(rx.take(out));
}

TEST(SensorReceiverTest, OverwrittenSnapshotIsCounted) {
  SensorReceiver rx;
  feed(rx, encode(make_sample(0.1), 0));
  feed(rx, encode(make_sample(0.2), 1));
  SensorSample out;
  ASSERT_TRUE(rx.take(out));
  EXPECT_NEAR(out.pos_m[0], 1.2345 * 0.2, 1e-4);
  EXPECT_EQ(rx.counters().overwritten, 1u);
  EXPECT_FALSE(rx.take(out));
}

TEST(TruthFrames, RoundTripAndOwnCounterStream) {
  TruthSample t{1.5, {-3.25, 4.125, -0.5}};
  std::array<CanFrame, kTruthFrameCount> f{};
  ASSERT_EQ(encode_truth_frames(t, AliveCounter(7), f), 0u);
  EXPECT_EQ(f[0].id, 0x1F0u);
  EXPECT_EQ(f[1].id, 0x1F1u);
  TruthReceiver rx;
  EXPECT_EQ(rx.on_frame(f[0]), RxStatus::kOkFirst);
  TruthSample out;
  EXPECT_FALSE(rx.take(out)) << "0x1F1 closes the pair";
  EXPECT_EQ(rx.on_frame(f[1]), RxStatus::kOkFirst);
  ASSERT_TRUE(rx.take(out));
  EXPECT_NEAR(out.mass_kg, 1.5, 0.5e-6);
  EXPECT_NEAR(out.dist_mps2[0], -3.25, 0.5e-5);
  EXPECT_NEAR(out.dist_mps2[1], 4.125, 0.5e-5);
  EXPECT_NEAR(out.dist_mps2[2], -0.5, 0.5e-5);
  // Sensor frames are not part of the truth stream.
  EXPECT_EQ(rx.on_frame(encode(make_sample(0.0), 0)[0]), RxStatus::kUnknownId);
}

TEST(TruthFrames, MassSaturatesAndFlags) {
  TruthSample t{8.388608, {0.0, 0.0, kNan}};  // mass one step beyond 8.388607 kg
  std::array<CanFrame, kTruthFrameCount> f{};
  EXPECT_EQ(encode_truth_frames(t, AliveCounter(0), f), 2u);
  EXPECT_EQ(f[0].data[1] & 0x30, 0x30);
  TruthReceiver rx;
  rx.on_frame(f[0]);
  rx.on_frame(f[1]);
  TruthSample out;
  std::uint16_t mask = 0;
  ASSERT_TRUE(rx.take(out, mask));
  EXPECT_EQ(mask, 0x3u);
  EXPECT_DOUBLE_EQ(out.mass_kg, 8388607 * 1e-6);
  EXPECT_DOUBLE_EQ(out.dist_mps2[2], 0.0);
}

// ---- Sets across the 15-cycle counter wrap ---------------------------------------------------

namespace {
constexpr std::uint64_t kTs_us = 10'000;

windhover::hal::ReceivedFrame at(const CanFrame& f, std::uint64_t rx_us) { return {f, rx_us}; }
}  // namespace

// The sequence that once delivered stale pos_x/pos_y: of the set with counter 5 only 0x100
// arrives, 15 cycles are lost entirely, then the next set with counter 5 arrives whole. Its
// 0x100 is refused as a repeat; the old 0x100 must not complete the set.
TEST(SensorReceiverWrapTest, LoneFrameFifteenCyclesOldNeverCompletesASet) {
  for (const bool timed : {true, false}) {
    SensorReceiver rx;
    SensorSample out;
    const auto first = encode(make_sample(0.1), 4);
    for (const CanFrame& f : first) timed ? rx.on_frame(at(f, 0)) : rx.on_frame(f);
    ASSERT_TRUE(rx.take(out));
    const auto old_set = encode(make_sample(0.2), 5);  // cycle 1
    timed ? rx.on_frame(at(old_set[0], kTs_us)) : rx.on_frame(old_set[0]);
    const auto fresh = encode(make_sample(0.9), 5);    // cycle 16: same counter
    for (std::size_t i = 0; i < kSensorFrameCount; ++i) {
      const RxStatus st = timed ? rx.on_frame(at(fresh[i], 16 * kTs_us)) : rx.on_frame(fresh[i]);
      EXPECT_EQ(st, i == 0 ? RxStatus::kRepeated : RxStatus::kOk) << timed << " " << i;
    }
    EXPECT_FALSE(rx.take(out)) << "stale 0x100 of cycle 1 delivered with cycle 16 (timed " << timed
                               << "): pos_x " << out.pos_m[0];
    // Dropped twice: the lone 0x100 when cycle 16 began, then 0x101..0x107 closed incomplete.
    EXPECT_EQ(rx.counters().incomplete_snapshot, 2u);
    // The next cycle is whole again and is delivered, fresh in every field.
    const auto next = encode(make_sample(1.0), 6);
    for (const CanFrame& f : next) timed ? rx.on_frame(at(f, 17 * kTs_us)) : rx.on_frame(f);
    ASSERT_TRUE(rx.take(out));
    EXPECT_NEAR(out.pos_m[0], make_sample(1.0).pos_m[0], 1e-3);
    EXPECT_NEAR(out.pos_m[1], make_sample(1.0).pos_m[1], 1e-3);
  }
}

// The same aliasing when the new cycle's 0x100 is lost too: only the receive times can tell.
TEST(SensorReceiverWrapTest, SetSpanningMoreThanTheMaxSpanIsAbandoned) {
  SensorReceiver rx;
  SensorSample out;
  const auto first = encode(make_sample(0.1), 4);
  for (const CanFrame& f : first) rx.on_frame(at(f, 0));
  ASSERT_TRUE(rx.take(out));
  rx.on_frame(at(encode(make_sample(0.2), 5)[0], kTs_us));
  const auto fresh = encode(make_sample(0.9), 5);
  for (std::size_t i = 1; i < kSensorFrameCount; ++i) rx.on_frame(at(fresh[i], 16 * kTs_us));
  EXPECT_FALSE(rx.take(out));
  EXPECT_EQ(rx.counters().incomplete_snapshot, 2u);
  // Within the span a set straddling two receive batches is still one cycle.
  const auto next = encode(make_sample(1.0), 6);
  for (std::size_t i = 0; i < kSensorFrameCount; ++i) {
    rx.on_frame(at(next[i], 17 * kTs_us + (i < 4 ? 0 : SensorReceiver::kDefaultMaxSetSpan_us)));
  }
  EXPECT_TRUE(rx.take(out));
}

// Receive stamps of one set may step back a little (a SocketCAN port converts each batch's
// kernel stamps with its own realtime/monotonic pair): the set is still one cycle. Found on vcan,
// where such a set was abandoned and the two-process lockstep flight stalled.
TEST(SensorReceiverWrapTest, StampsSteppingBackWithinTheSpanKeepTheSet) {
  SensorReceiver rx;
  SensorSample out;
  const auto f = encode(make_sample(0.4), 3);
  for (std::size_t i = 0; i < kSensorFrameCount; ++i) {
    EXPECT_TRUE(windhover::can::accepted(rx.on_frame(at(f[i], 50'000 - (i < 2 ? 0 : 7))))) << i;
  }
  ASSERT_TRUE(rx.take(out));
  EXPECT_NEAR(out.pos_m[0], make_sample(0.4).pos_m[0], 1e-3);
  EXPECT_EQ(rx.counters().incomplete_snapshot, 0u);
  // Beyond the span, backwards as forwards, the frames are not of one cycle.
  const auto g = encode(make_sample(0.5), 4);
  const std::uint64_t t0 = 1'000'000;
  for (std::size_t i = 0; i < kSensorFrameCount; ++i) {
    rx.on_frame(at(g[i], i == 0 ? t0 : t0 - SensorReceiver::kDefaultMaxSetSpan_us - 1));
  }
  EXPECT_FALSE(rx.take(out));
  // Dropped twice: the lone 0x100 when 0x101 came, then 0x101..0x107 closed without it.
  EXPECT_EQ(rx.counters().incomplete_snapshot, 2u);
}

// With receive times a duplicated frame is recognised as such and costs nothing.
TEST(SensorReceiverWrapTest, DuplicateWithinTheSpanKeepsTheSet) {
  SensorReceiver rx;
  SensorSample out;
  const auto f = encode(make_sample(0.3), 2);
  for (std::size_t i = 0; i < kSensorFrameCount; ++i) {
    rx.on_frame(at(f[i], 100));
    if (i == 3) {
      EXPECT_EQ(rx.on_frame(at(f[i], 101)), RxStatus::kRepeated);
    }
  }
  EXPECT_TRUE(rx.take(out));
  EXPECT_EQ(rx.counters().incomplete_snapshot, 0u);
}
