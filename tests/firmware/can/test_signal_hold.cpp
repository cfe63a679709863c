// The sensor receiver's hold rule (SignalHold, docs/can-protocol.md "Frames lost from a
// snapshot"): a lost frame costs its own two signals for one period, not the snapshot; older
// than that, or with nothing to hold from, the snapshot is not delivered (its frames are still
// the last values of the next cycle). E2E refusals stay.
#include "firmware/can/sensor_frames.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

using namespace windhover::can;
using windhover::hal::CanFrame;

namespace {

constexpr double kTs = 0.01;

/// A state at sample k, with values that change from tick to tick (and, within a tick, differ
/// per signal), so that a held or extrapolated value is told apart from a measured one.
SensorSample state(std::uint32_t k) {
  const double t = static_cast<double>(k) * kTs;
  SensorSample s;
  s.pos_m = {1.0 + 2.0 * t, -3.0 + 0.5 * t * t, 20.0 - t};
  s.vel_mps = {2.0, 1.0 * t, -1.0};
  s.acc_mps2 = {0.25 + t, 1.0, -0.5 * t};
  s.att_rad = {0.1 + 0.2 * t, -0.05 + 0.1 * t, 0.3 + 0.05 * t};
  s.rate_radps = {0.2 + t, 0.1 - t, 0.05 + 0.5 * t};
  s.tick = 100 + k;
  return s;
}

/// Feeds the snapshot of sample k (counter k mod 15) but the frames whose bit is set in `lost`.
void feed(SensorReceiver& rx, std::uint32_t k, std::uint8_t lost = 0) {
  std::array<CanFrame, kSensorFrameCount> f{};
  encode_sensor_frames(state(k), AliveCounter(static_cast<std::uint8_t>(k % 15)), f);
  for (std::size_t i = 0; i < f.size(); ++i) {
    if ((lost & (1u << i)) == 0) rx.on_frame(f[i]);
  }
}

/// What the receiver decodes of a complete snapshot of sample k (the wire's rounding included).
SensorSample decoded(std::uint32_t k) {
  SensorReceiver rx;
  feed(rx, k);
  SensorSample s;
  EXPECT_TRUE(rx.take(s));
  return s;
}

SensorReceiver with_hold() { return SensorReceiver(2, FrameSetReceiver::kDefaultMaxSetSpan_us, SignalHold{kTs}); }

}  // namespace

TEST(SignalHold, CompleteSnapshotsAreDeliveredExactlyAsWithoutTheHold) {
  SensorReceiver plain;
  SensorReceiver held = with_hold();
  for (std::uint32_t k = 0; k < 40; ++k) {
    feed(plain, k);
    feed(held, k);
    SensorSample a, b;
    ASSERT_TRUE(plain.take(a));
    ASSERT_TRUE(held.take(b));
    EXPECT_EQ(a.pos_m, b.pos_m);
    EXPECT_EQ(a.vel_mps, b.vel_mps);
    EXPECT_EQ(a.acc_mps2, b.acc_mps2);
    EXPECT_EQ(a.att_rad, b.att_rad);
    EXPECT_EQ(a.rate_radps, b.rate_radps);
    EXPECT_EQ(a.tick, b.tick);
    EXPECT_EQ(b.fresh_frames, kAllSensorFrames);
  }
  EXPECT_EQ(held.counters().partial_snapshots, 0u);
  EXPECT_EQ(held.counters().incomplete_snapshot, 0u);
}

TEST(SignalHold, WithoutTheHoldALostFrameStillCostsTheSnapshot) {
  SensorReceiver rx;
  feed(rx, 0);
  SensorSample s;
  ASSERT_TRUE(rx.take(s));
  feed(rx, 1, 1u << 3);
  EXPECT_FALSE(rx.take(s));
  EXPECT_EQ(rx.counters().incomplete_snapshot, 1u);
}

TEST(SignalHold, EachLostFrameCostsOnlyItsOwnSignalsByTheRule) {
  for (std::size_t lost = 0; lost < kSensorFrameCount; ++lost) {
    SCOPED_TRACE(lost);
    SensorReceiver rx = with_hold();
    feed(rx, 0);
    SensorSample prev;
    ASSERT_TRUE(rx.take(prev));
    feed(rx, 1, static_cast<std::uint8_t>(1u << lost));
    SensorSample s;
    ASSERT_TRUE(rx.take(s));
    EXPECT_EQ(s.fresh_frames, static_cast<std::uint8_t>(kAllSensorFrames & ~(1u << lost)));
    EXPECT_EQ(rx.counters().partial_snapshots, 1u);
    EXPECT_EQ(rx.counters().incomplete_snapshot, 1u);
    EXPECT_EQ(rx.counters().held_too_old, 0u);

    // The expected sample: measured values of sample 1, the lost frame's two by the rule.
    SensorSample e = decoded(1);
    const auto trapezoid = [](double x, double d0, double d1) { return x + 0.5 * (d0 + d1) * kTs; };
    switch (lost) {
      case 0:  // positions X, Y: the last plus the trapezoid of the last and this velocity
        e.pos_m[0] = trapezoid(prev.pos_m[0], prev.vel_mps[0], e.vel_mps[0]);
        e.pos_m[1] = trapezoid(prev.pos_m[1], prev.vel_mps[1], e.vel_mps[1]);
        break;
      case 1:  // vel_z from this acceleration, then pos_z from the two velocities
        e.vel_mps[2] = prev.vel_mps[2] + e.acc_mps2[2] * kTs;
        e.pos_m[2] = trapezoid(prev.pos_m[2], prev.vel_mps[2], e.vel_mps[2]);
        break;
      case 2:
        e.vel_mps[0] = prev.vel_mps[0] + e.acc_mps2[0] * kTs;
        e.vel_mps[1] = prev.vel_mps[1] + e.acc_mps2[1] * kTs;
        break;
      case 3:  // accelerations held
        e.acc_mps2[0] = prev.acc_mps2[0];
        e.acc_mps2[1] = prev.acc_mps2[1];
        break;
      case 4:
        e.acc_mps2[2] = prev.acc_mps2[2];
        e.att_rad[2] = trapezoid(prev.att_rad[2], prev.rate_radps[2], e.rate_radps[2]);
        break;
      case 5:  // angles from the two rates
        e.att_rad[0] = trapezoid(prev.att_rad[0], prev.rate_radps[0], e.rate_radps[0]);
        e.att_rad[1] = trapezoid(prev.att_rad[1], prev.rate_radps[1], e.rate_radps[1]);
        break;
      case 6:  // rates held
        e.rate_radps[0] = prev.rate_radps[0];
        e.rate_radps[1] = prev.rate_radps[1];
        break;
      case 7:  // the closing frame: rate_r held, the tick one on
        e.rate_radps[2] = prev.rate_radps[2];
        e.tick = prev.tick + 1;
        break;
      default: break;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(s.pos_m[i], e.pos_m[i]) << i;
      EXPECT_DOUBLE_EQ(s.vel_mps[i], e.vel_mps[i]) << i;
      EXPECT_DOUBLE_EQ(s.acc_mps2[i], e.acc_mps2[i]) << i;
      EXPECT_DOUBLE_EQ(s.att_rad[i], e.att_rad[i]) << i;
      EXPECT_DOUBLE_EQ(s.rate_radps[i], e.rate_radps[i]) << i;
    }
    EXPECT_EQ(s.tick, e.tick);
    // A held value differs from the measured one (the state changes every tick), so the rule,
    // not the wire, gave it.
    const SensorSample m = decoded(1);
    EXPECT_FALSE(s.pos_m == m.pos_m && s.vel_mps == m.vel_mps && s.acc_mps2 == m.acc_mps2 &&
                 s.att_rad == m.att_rad && s.rate_radps == m.rate_radps && s.tick == m.tick);
  }
}

TEST(SignalHold, AFrameLostTwiceInARowIsTooOldAndTheSnapshotIsNotDelivered) {
  SensorReceiver rx = with_hold();
  feed(rx, 0);
  SensorSample s;
  ASSERT_TRUE(rx.take(s));
  feed(rx, 1, 1u << 5);
  ASSERT_TRUE(rx.take(s));
  feed(rx, 2, 1u << 5);  // 0x105's last value would be two periods old
  EXPECT_FALSE(rx.take(s));
  EXPECT_EQ(rx.counters().held_too_old, 1u);
  // 0x105 comes again, but its counter jumped by 3, beyond max_delta 2: E2E refuses it (as it
  // always did), so it is missing a third time.
  feed(rx, 3);
  EXPECT_FALSE(rx.take(s));
  EXPECT_EQ(rx.counters().wrong_sequence, 1u);
  EXPECT_EQ(rx.counters().held_too_old, 2u);
  feed(rx, 4);  // a complete snapshot starts over
  ASSERT_TRUE(rx.take(s));
  EXPECT_EQ(s.tick, state(4).tick);
  EXPECT_EQ(s.fresh_frames, kAllSensorFrames);
  feed(rx, 5, 1u << 0);
  EXPECT_TRUE(rx.take(s));
}

// With a receiver whose E2E check tolerates the jump (max_delta 4), the hold alone decides.
TEST(SignalHold, TheFramesOfASetNotDeliveredAreStillTheLastValues) {
  SensorReceiver rx(4, FrameSetReceiver::kDefaultMaxSetSpan_us, SignalHold{kTs});
  feed(rx, 0);
  SensorSample s;
  ASSERT_TRUE(rx.take(s));
  feed(rx, 1, 1u << 5);
  ASSERT_TRUE(rx.take(s));
  feed(rx, 2, 1u << 5);
  EXPECT_FALSE(rx.take(s));  // 0x105 too old; 0x102 of sample 2 came, though
  feed(rx, 3, 1u << 2);
  ASSERT_TRUE(rx.take(s));
  const SensorSample m2 = decoded(2);
  const SensorSample m3 = decoded(3);
  EXPECT_DOUBLE_EQ(s.vel_mps[0], m2.vel_mps[0] + m3.acc_mps2[0] * kTs);
  EXPECT_DOUBLE_EQ(s.vel_mps[1], m2.vel_mps[1] + m3.acc_mps2[1] * kTs);
  EXPECT_EQ(s.att_rad, m3.att_rad);
  EXPECT_EQ(s.fresh_frames, static_cast<std::uint8_t>(kAllSensorFrames & ~(1u << 2)));
}

TEST(SignalHold, APositionWhoseLastVelocityIsTooOldIntegratesThisVelocityAlone) {
  SensorReceiver rx(4, FrameSetReceiver::kDefaultMaxSetSpan_us, SignalHold{kTs});
  feed(rx, 0);
  SensorSample s;
  ASSERT_TRUE(rx.take(s));
  feed(rx, 1, 1u << 2);
  ASSERT_TRUE(rx.take(s));
  feed(rx, 2, 1u << 2);  // 0x102 two periods old: not delivered, its value stays of sample 0
  EXPECT_FALSE(rx.take(s));
  feed(rx, 3, 1u << 0);  // 0x100 lost; 0x100 of sample 2 came, 0x102 is back
  ASSERT_TRUE(rx.take(s));
  const SensorSample m2 = decoded(2);
  const SensorSample m3 = decoded(3);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(s.pos_m[i], m2.pos_m[i] + m3.vel_mps[i] * kTs - 0.5 * m3.acc_mps2[i] * kTs * kTs);
  }
}

TEST(SignalHold, DifferentFramesLostInConsecutiveCyclesAreEachHeldOnce) {
  SensorReceiver rx = with_hold();
  feed(rx, 0);
  SensorSample s;
  ASSERT_TRUE(rx.take(s));
  for (std::uint32_t k = 1; k < 9; ++k) {
    feed(rx, k, static_cast<std::uint8_t>(1u << (k % kSensorFrameCount)));
    ASSERT_TRUE(rx.take(s)) << k;
    EXPECT_EQ(s.tick, state(k).tick);
  }
  EXPECT_EQ(rx.counters().partial_snapshots, 8u);
}

TEST(SignalHold, NothingToHoldFromOrAGapInTheTicks) {
  SensorReceiver rx = with_hold();
  SensorSample s;
  feed(rx, 0, 1u << 1);  // no earlier snapshot
  EXPECT_FALSE(rx.take(s));
  EXPECT_EQ(rx.counters().held_too_old, 1u);
  feed(rx, 1);
  ASSERT_TRUE(rx.take(s));
  EXPECT_FALSE(rx.take(s));  // a tick without frames
  feed(rx, 3, 1u << 1);      // the last values are of sample 1: two periods old
  EXPECT_FALSE(rx.take(s));
  EXPECT_EQ(rx.counters().held_too_old, 2u);
}

TEST(SignalHold, AllFramesLostIsNoSnapshot) {
  SensorReceiver rx = with_hold();
  feed(rx, 0);
  SensorSample s;
  ASSERT_TRUE(rx.take(s));
  feed(rx, 1, kAllSensorFrames);
  EXPECT_FALSE(rx.take(s));
  EXPECT_EQ(rx.counters().partial_snapshots, 0u);
}

TEST(SignalHold, ACorruptedFrameIsStillRefusedAndCountedAndOnlyItsSignalsHeld) {
  for (std::size_t bad : {std::size_t{2}, std::size_t{7}}) {  // inside the set, and the closing frame
    SCOPED_TRACE(bad);
    SensorReceiver rx = with_hold();
    feed(rx, 0);
    SensorSample s;
    ASSERT_TRUE(rx.take(s));
    std::array<CanFrame, kSensorFrameCount> f{};
    encode_sensor_frames(state(1), AliveCounter(1), f);
    f[bad].data[4] ^= 0x10u;  // one bit of signal A: the CRC no longer matches
    for (const CanFrame& frame : f) {
      const RxStatus st = rx.on_frame(frame);
      if (&frame == &f[bad]) {
        EXPECT_EQ(st, RxStatus::kBadCrc);
      }
    }
    EXPECT_EQ(rx.counters().bad_crc, 1u);
    ASSERT_TRUE(rx.take(s));
    EXPECT_EQ(s.fresh_frames, static_cast<std::uint8_t>(kAllSensorFrames & ~(1u << bad)));
    EXPECT_EQ(s.tick, state(1).tick);
  }
}

TEST(SignalHold, TheRestOfACycleTakenEarlyIsNotDeliveredAgain) {
  // take() comes while a cycle is still arriving (real time): it gets what came, and the
  // cycle's late frames do not make a second snapshot of the same tick.
  SensorReceiver rx = with_hold();
  feed(rx, 0);
  SensorSample s;
  ASSERT_TRUE(rx.take(s));
  std::array<CanFrame, kSensorFrameCount> f{};
  encode_sensor_frames(state(1), AliveCounter(1), f);
  for (std::size_t i = 0; i < 5; ++i) rx.on_frame(f[i]);
  ASSERT_TRUE(rx.take(s));
  EXPECT_EQ(s.fresh_frames, 0x1Fu);
  EXPECT_EQ(s.tick, state(1).tick);
  for (std::size_t i = 5; i < f.size(); ++i) rx.on_frame(f[i]);
  EXPECT_FALSE(rx.take(s));
  feed(rx, 2);
  ASSERT_TRUE(rx.take(s));
  EXPECT_EQ(s.tick, state(2).tick);
}
