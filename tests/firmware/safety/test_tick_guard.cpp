// The tick guard: fresh, late and predicted ticks; learning only from observed periods; the
// prediction; the frozen and the sensor-fault classification that feeds the failsafe.
#include "firmware/safety/tick_guard.hpp"

#include <gtest/gtest.h>

using namespace windhover;
using safety::Source;

namespace {

constexpr double kTs = 0.01;

can::SensorSample sample(std::uint32_t tick) {
  can::SensorSample s;
  const double t = static_cast<double>(tick) * kTs;
  s.pos_m = {t, 2.0 * t, 20.0 - t};
  s.vel_mps = {1.0, 2.0, -1.0};
  s.acc_mps2 = {0.0, 0.0, 0.0};
  s.att_rad = {0.01 * t, -0.02 * t, 0.0};
  s.rate_radps = {0.01, -0.02, 0.0};
  s.tick = tick;
  return s;
}

struct Harness {
  safety::TickGuard guard{safety::FailsafeLimits{}, kTs};
  can::RxCounters rx{};
  std::uint64_t tick = 0;

  safety::TickPlan fresh(std::uint32_t sample_tick, bool sent = true,
                         std::uint8_t fresh_frames = can::kAllSensorFrames) {
    can::SensorSample s = sample(sample_tick);
    s.fresh_frames = fresh_frames;
    const safety::TickPlan p = guard.plan(tick++, &s, rx, {});
    guard.commanded({0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, sent, true);
    return p;
  }
  safety::TickPlan none() {
    const safety::TickPlan p = guard.plan(tick++, nullptr, rx, {});
    guard.commanded({0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, true, true);
    return p;
  }
};

}  // namespace

TEST(TickGuardTest, NothingBeforeTheFirstSnapshotAndNoFaultEither) {
  Harness h;
  for (int i = 0; i < 100; ++i) EXPECT_EQ(h.none().source, Source::kNone);
  EXPECT_FALSE(h.guard.failsafe().engaged());  // waiting for the plant is not a sensor fault
  EXPECT_EQ(h.fresh(0).source, Source::kFresh);
}

TEST(TickGuardTest, LearnsOnlyFromConsecutiveObservedCommandedPeriods) {
  Harness h;
  EXPECT_FALSE(h.fresh(0).learn);  // no period yet
  const safety::TickPlan p1 = h.fresh(1);
  EXPECT_TRUE(p1.learn);
  EXPECT_TRUE(p1.integrate);
  EXPECT_FALSE(p1.rebase);
  // A predicted tick: no learning, integrators held, derivative rebuilt.
  const safety::TickPlan p2 = h.none();
  EXPECT_EQ(p2.source, Source::kPredicted);
  EXPECT_FALSE(p2.learn);
  EXPECT_FALSE(p2.integrate);
  EXPECT_TRUE(p2.rebase);
  // The first observed tick after it: the period [2, 3] starts at a predicted attitude.
  const safety::TickPlan p3 = h.fresh(3);
  EXPECT_EQ(p3.source, Source::kFresh);
  EXPECT_FALSE(p3.learn);
  EXPECT_TRUE(p3.rebase);
  EXPECT_TRUE(h.fresh(4).learn);
  // A command that did not reach the port: the next period is not learnt from.
  h.fresh(5, /*sent=*/false);
  EXPECT_FALSE(h.fresh(6).learn);
  EXPECT_TRUE(h.fresh(7).learn);
}

TEST(TickGuardTest, LearnsFromAPeriodMeasuredAtBothEndsWhateverTheReceiverHeld) {
  // fresh_frames bit i: frame 0x100 + i came. A sample needs the acceleration (0x103, 0x104)
  // and the attitude (0x105) at its end and the attitude at its start; positions, velocities,
  // rates and the tick may be held.
  constexpr auto all_but = [](unsigned frame) {
    return static_cast<std::uint8_t>(can::kAllSensorFrames & ~(1u << frame));
  };
  Harness h;
  h.fresh(0);
  std::uint32_t k = 1;
  for (unsigned frame : {0u, 1u, 2u, 6u, 7u}) {
    const safety::TickPlan p = h.fresh(k++, true, all_but(frame));
    EXPECT_EQ(p.source, Source::kFresh);
    EXPECT_TRUE(p.learn) << frame;
  }
  h.fresh(k++);
  h.fresh(k++);
  h.fresh(k++);
  ASSERT_EQ(k, 9u);
  EXPECT_FALSE(h.fresh(9, true, all_but(3)).learn);  // X, Y acceleration held at the end
  EXPECT_TRUE(h.fresh(10).learn);                     // the start needs only the attitude
  EXPECT_FALSE(h.fresh(11, true, all_but(4)).learn);  // Z acceleration held
  EXPECT_TRUE(h.fresh(12).learn);
  EXPECT_FALSE(h.fresh(13, true, all_but(5)).learn);  // attitude held at the end ...
  EXPECT_FALSE(h.fresh(14).learn);                    // ... so the next period's start too
  EXPECT_TRUE(h.fresh(15).learn);
  // A command computed from held values is still the command applied: learnt from.
  h.fresh(16, true, all_but(0));
  EXPECT_TRUE(h.fresh(17).learn);
}

TEST(TickGuardTest, PredictsWithTheCommandedAccelerations) {
  Harness h;
  h.fresh(0);
  can::SensorSample s1 = sample(1);
  s1.acc_mps2 = {0.5, 0.0, 0.0};  // measured over [0, 1], when 0 was commanded: offset 0.5
  h.guard.plan(h.tick++, &s1, h.rx, {});
  h.guard.commanded({1.0, 0.0, -2.0}, {3.0, 0.0, 0.0}, true, true);
  const safety::TickPlan p = h.guard.plan(h.tick++, nullptr, h.rx, {});
  ASSERT_EQ(p.source, Source::kPredicted);
  const double ax = 1.0 + 0.5;
  const double az = -2.0;
  EXPECT_DOUBLE_EQ(p.sample.pos_m[0], s1.pos_m[0] + s1.vel_mps[0] * kTs + 0.5 * ax * kTs * kTs);
  EXPECT_DOUBLE_EQ(p.sample.vel_mps[0], s1.vel_mps[0] + ax * kTs);
  EXPECT_DOUBLE_EQ(p.sample.vel_mps[2], s1.vel_mps[2] + az * kTs);
  EXPECT_DOUBLE_EQ(p.sample.rate_radps[0], s1.rate_radps[0] + 3.0 * kTs);
  EXPECT_DOUBLE_EQ(p.sample.att_rad[0], s1.att_rad[0] + s1.rate_radps[0] * kTs + 0.5 * 3.0 * kTs * kTs);
  EXPECT_EQ(p.sample.tick, 2u);
}

TEST(TickGuardTest, LateSnapshotIsPredictedForwardAndRealigns) {
  Harness h;
  h.fresh(0);
  h.fresh(1);
  h.none();                          // tick 2: nothing
  const safety::TickPlan late = h.fresh(2);  // tick 3 gets the snapshot of tick 2
  EXPECT_EQ(late.source, Source::kLate);
  EXPECT_FALSE(late.learn);
  EXPECT_FALSE(late.integrate);
  EXPECT_EQ(late.sample.tick, 3u);
  EXPECT_NEAR(late.sample.pos_m[0], sample(3).pos_m[0], 1e-12);
  // Snapshot 4 on time at tick 4: fresh again, but not learnt from (tick 3 was late).
  const safety::TickPlan p4 = h.fresh(4);
  EXPECT_EQ(p4.source, Source::kFresh);
  EXPECT_FALSE(p4.learn);
  EXPECT_TRUE(h.fresh(5).learn);
  EXPECT_EQ(h.guard.counters().late_ticks, 1u);
}

// A plant whose sample ticks run one behind the task's from the start is not "late" for ever.
TEST(TickGuardTest, ConstantOffsetBetweenTaskAndPlantTicksIsNotLateness) {
  Harness h;
  h.tick = 7;
  for (std::uint32_t k = 0; k < 50; ++k) EXPECT_EQ(h.fresh(k).source, Source::kFresh) << k;
  EXPECT_EQ(h.guard.counters().late_ticks, 0u);
}

TEST(TickGuardTest, FrozenValuesAreNotFreshAndEngageTheFailsafe) {
  Harness h;
  h.fresh(0);
  can::SensorSample frozen = sample(1);
  h.guard.plan(h.tick++, &frozen, h.rx, {});
  h.guard.commanded({}, {}, true, true);
  const std::uint32_t timeout = h.guard.failsafe().limits().sensor_timeout_ticks;
  for (std::uint32_t k = 2; k < 2 + timeout + 1; ++k) {
    can::SensorSample s = sample(1);
    s.tick = k;  // counters and tick advance, values do not
    const safety::TickPlan p = h.guard.plan(h.tick++, &s, h.rx, {});
    h.guard.commanded({}, {}, true, true);
    EXPECT_EQ(p.source, Source::kPredicted);
  }
  EXPECT_EQ(h.guard.failsafe().level(), safety::Level::kHold);
  EXPECT_EQ(h.guard.failsafe().transition(0).reason, safety::Reason::kSensorFrozen);
  EXPECT_EQ(h.guard.counters().frozen_snapshots, timeout + 1);
}

TEST(TickGuardTest, ClassifiesTheGapByWhatTheReceiverRejected) {
  struct Case {
    std::uint32_t can::RxCounters::*field;
    safety::Reason reason;
  };
  for (const Case c : {Case{&can::RxCounters::bad_crc, safety::Reason::kSensorCrc},
                       Case{&can::RxCounters::wrong_sequence, safety::Reason::kSensorSequence},
                       Case{&can::RxCounters::repeated, safety::Reason::kSensorStale}}) {
    Harness h;
    h.fresh(0);
    for (int i = 0; i < 30; ++i) {
      h.rx.*(c.field) += 8;
      h.none();
    }
    ASSERT_TRUE(h.guard.failsafe().engaged());
    EXPECT_EQ(h.guard.failsafe().transition(0).reason, c.reason);
    EXPECT_EQ(h.guard.failsafe().transition(0).tick, 26u);  // the 26th tick without data
  }
  Harness h;
  h.fresh(0);
  for (int i = 0; i < 30; ++i) h.none();
  EXPECT_EQ(h.guard.failsafe().transition(0).reason, safety::Reason::kSensorMissing);
}

TEST(TickGuardTest, NonFiniteOutputHoldsFromTheNextTick) {
  Harness h;
  h.fresh(0);
  h.guard.plan(h.tick++, nullptr, h.rx, {});
  h.guard.commanded({}, {}, true, /*finite=*/false);
  EXPECT_EQ(h.guard.counters().non_finite_outputs, 1u);
  const safety::TickPlan p = h.fresh(2);
  EXPECT_EQ(p.level, safety::Level::kHold);
  EXPECT_TRUE(p.level_changed);
  EXPECT_EQ(h.guard.failsafe().transition(0).reason, safety::Reason::kNonFiniteControl);
}
