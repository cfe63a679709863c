// The failsafe state machine: every transition, its timing, its reason, and the log.
#include "firmware/safety/failsafe.hpp"

#include <gtest/gtest.h>

#include <limits>

using namespace windhover::safety;

namespace {

TickObservation sensor(Reason r) {
  TickObservation o;
  o.sensor_fault = r;
  return o;
}

// Feeds `n` ticks of obs from tick `t`; returns the tick after the last.
std::uint64_t feed(Failsafe& fs, std::uint64_t t, std::uint32_t n, const TickObservation& obs) {
  for (std::uint32_t i = 0; i < n; ++i) fs.update(t++, obs);
  return t;
}

}  // namespace

TEST(FailsafeTest, NominalWhileDataIsUsable) {
  Failsafe fs;
  feed(fs, 0, 1000, TickObservation{});
  EXPECT_EQ(fs.level(), Level::kNominal);
  EXPECT_FALSE(fs.engaged());
  EXPECT_EQ(fs.transitions(), 0u);
}

// For each sensor cause: the timeout-th unusable tick is still nominal, the next one holds.
TEST(FailsafeTest, EachSensorCauseHoldsExactlyAfterTheTimeout) {
  for (const Reason r : {Reason::kSensorMissing, Reason::kSensorStale, Reason::kSensorSequence,
                         Reason::kSensorCrc, Reason::kSensorFrozen}) {
    SCOPED_TRACE(std::string(name(r)));
    Failsafe fs;
    const FailsafeLimits lim;
    std::uint64_t t = feed(fs, 0, 50, TickObservation{});
    t = feed(fs, t, lim.sensor_timeout_ticks, sensor(r));
    EXPECT_EQ(fs.level(), Level::kNominal);
    EXPECT_EQ(fs.update(t, sensor(r)), Level::kHold);
    ASSERT_EQ(fs.logged(), 1u);
    EXPECT_EQ(fs.transition(0).tick, t);
    EXPECT_EQ(fs.transition(0).from, Level::kNominal);
    EXPECT_EQ(fs.transition(0).to, Level::kHold);
    EXPECT_EQ(fs.transition(0).reason, r);
    ++t;
    // Blind in hold: hold_blind_ticks more, then the motors stop.
    t = feed(fs, t, lim.hold_blind_ticks - 1, sensor(r));
    EXPECT_EQ(fs.level(), Level::kHold);
    EXPECT_EQ(fs.update(t, sensor(r)), Level::kMotorStop);
    ASSERT_EQ(fs.logged(), 2u);
    EXPECT_EQ(fs.transition(1).from, Level::kHold);
    EXPECT_EQ(fs.transition(1).to, Level::kMotorStop);
    EXPECT_EQ(fs.transition(1).tick, t);
    EXPECT_EQ(fs.transitions(), 2u);
  }
}

TEST(FailsafeTest, GapsShorterThanTheTimeoutNeverEngage) {
  Failsafe fs;
  std::uint64_t t = 0;
  for (int n = 0; n < 100; ++n) {
    t = feed(fs, t, fs.limits().sensor_timeout_ticks, sensor(Reason::kSensorMissing));
    t = feed(fs, t, 1, TickObservation{});
  }
  EXPECT_FALSE(fs.engaged());
  EXPECT_EQ(fs.unusable_ticks()[static_cast<int>(Reason::kSensorMissing)],
            100u * fs.limits().sensor_timeout_ticks);
}

TEST(FailsafeTest, HoldIsLatchedAndUsableDataResetsTheBlindTime) {
  Failsafe fs;
  std::uint64_t t = feed(fs, 0, 26, sensor(Reason::kSensorMissing));
  ASSERT_EQ(fs.level(), Level::kHold);
  // Data back: still hold (latched), and the blind count starts again.
  t = feed(fs, t, 500, TickObservation{});
  EXPECT_EQ(fs.level(), Level::kHold);
  t = feed(fs, t, 26, sensor(Reason::kSensorCrc));
  EXPECT_EQ(fs.level(), Level::kHold);  // 26 blind ticks < 100
  t = feed(fs, t, 80, sensor(Reason::kSensorCrc));
  EXPECT_EQ(fs.level(), Level::kMotorStop);
  EXPECT_EQ(fs.transition(1).reason, Reason::kSensorCrc);
}

TEST(FailsafeTest, GapReasonIsTheDominantCause) {
  Failsafe fs;
  std::uint64_t t = feed(fs, 0, 5, sensor(Reason::kSensorMissing));
  t = feed(fs, t, 20, sensor(Reason::kSensorFrozen));
  fs.update(t, sensor(Reason::kSensorMissing));
  ASSERT_EQ(fs.logged(), 1u);
  EXPECT_EQ(fs.transition(0).reason, Reason::kSensorFrozen);
}

TEST(FailsafeTest, EstimatorResetsWithinTheWindowFallBack) {
  Failsafe fs;
  TickObservation o;
  std::uint64_t t = 0;
  // Resets 250 ticks apart: never three within 200 ticks.
  for (std::uint32_t n = 1; n <= 4; ++n) {
    o.estimator_resets_total = n;
    t = feed(fs, t, 250, o);
  }
  EXPECT_EQ(fs.level(), Level::kNominal);
  // Then three 10 ticks apart: the third of them is three within 2 s.
  o.estimator_resets_total = 5;
  t = feed(fs, t, 10, o);
  o.estimator_resets_total = 6;
  t = feed(fs, t, 10, o);
  EXPECT_EQ(fs.level(), Level::kNominal);  // 4th at 750, 5th at 1000, 6th at 1010
  o.estimator_resets_total = 7;
  fs.update(t, o);
  EXPECT_EQ(fs.level(), Level::kEstimatorFallback);
  EXPECT_TRUE(fs.nominal_estimates());
  EXPECT_EQ(fs.transition(0).reason, Reason::kEstimatorDivergence);
}

TEST(FailsafeTest, NonFiniteEstimateFallsBackAtOnce) {
  Failsafe fs;
  TickObservation o;
  o.estimates_finite = false;
  EXPECT_EQ(fs.update(7, o), Level::kEstimatorFallback);
  EXPECT_EQ(fs.transition(0).tick, 7u);
}

TEST(FailsafeTest, DeadlineOverrunsShedTheLearning) {
  Failsafe fs;
  TickObservation o;
  std::uint64_t t = 0;
  // Four overruns a second: never five within 100 ticks.
  for (int n = 0; n < 20; ++n) {
    ++o.overruns_total;
    t = feed(fs, t, 25, o);
  }
  EXPECT_EQ(fs.level(), Level::kNominal);
  for (int n = 0; n < 4; ++n) {
    ++o.overruns_total;
    t = feed(fs, t, 1, o);
  }
  EXPECT_EQ(fs.level(), Level::kEstimatorFallback);
  EXPECT_EQ(fs.transition(0).reason, Reason::kDeadlineOverrun);
}

TEST(FailsafeTest, NonFiniteControlHolds) {
  Failsafe fs;
  TickObservation o;
  o.control_finite = false;
  EXPECT_EQ(fs.update(3, o), Level::kHold);
  EXPECT_EQ(fs.transition(0).reason, Reason::kNonFiniteControl);
}

TEST(FailsafeTest, LevelsOnlyGoUpAndEstimatesStayUntrustedInHold) {
  Failsafe fs;
  std::uint64_t t = feed(fs, 0, 26, sensor(Reason::kSensorMissing));
  ASSERT_EQ(fs.level(), Level::kHold);
  TickObservation o;
  o.estimates_finite = false;
  fs.update(t, o);
  EXPECT_EQ(fs.level(), Level::kHold);  // not down to the fallback level
  EXPECT_TRUE(fs.nominal_estimates());   // but the estimates are dropped
  EXPECT_EQ(fs.transitions(), 1u);
}

TEST(FailsafeTest, NamesAreDistinct) {
  for (std::uint8_t a = 0; a < kReasonCount; ++a) {
    EXPECT_NE(name(static_cast<Reason>(a)), "unknown");
    for (std::uint8_t b = 0; b < a; ++b) {
      EXPECT_NE(name(static_cast<Reason>(a)), name(static_cast<Reason>(b)));
    }
  }
  EXPECT_EQ(name(Level::kHold), "hold");
}

// Attitude failure: roll or pitch beyond the limit for tilt_ticks is still flown; the next tick
// stops the motors. A tick back within the limit restarts the count; a tick without a snapshot
// leaves it as it is; a tilt that is not a number counts as beyond.
TEST(FailsafeTest, TiltBeyondTheLimitForLongerThanItsTimeStopsTheMotors) {
  const FailsafeLimits lim;
  TickObservation tilted;
  tilted.tilt_rad = lim.tilt_limit_rad + 0.01;
  TickObservation level;
  level.tilt_rad = 0.2;
  TickObservation none;  // no snapshot this tick

  Failsafe fs;
  std::uint64_t t = feed(fs, 0, 100, level);
  t = feed(fs, t, lim.tilt_ticks - 1, tilted);
  t = feed(fs, t, 1, level);  // back within: the count restarts
  t = feed(fs, t, lim.tilt_ticks - 5, tilted);
  t = feed(fs, t, 3, none);   // predicted ticks: the count is kept
  t = feed(fs, t, 5, tilted); // tilt_ticks beyond in all
  EXPECT_EQ(fs.level(), Level::kNominal);
  EXPECT_FALSE(fs.engaged());
  EXPECT_EQ(fs.update(t, tilted), Level::kMotorStop);
  ASSERT_EQ(fs.logged(), 1u);
  EXPECT_EQ(fs.transition(0).tick, t);
  EXPECT_EQ(fs.transition(0).to, Level::kMotorStop);
  EXPECT_EQ(fs.transition(0).reason, Reason::kAttitudeFailure);
  EXPECT_EQ(name(Reason::kAttitudeFailure), "attitude_failure");

  Failsafe nan_fs;
  TickObservation nan_tilt;
  nan_tilt.tilt_rad = std::numeric_limits<double>::quiet_NaN();
  feed(nan_fs, 0, lim.tilt_ticks, nan_tilt);
  EXPECT_EQ(nan_fs.level(), Level::kNominal);
  EXPECT_EQ(nan_fs.update(lim.tilt_ticks, nan_tilt), Level::kMotorStop);

  // Exactly at the limit is within it.
  Failsafe at;
  TickObservation edge;
  edge.tilt_rad = lim.tilt_limit_rad;
  feed(at, 0, 10 * lim.tilt_ticks, edge);
  EXPECT_FALSE(at.engaged());
}

// A degraded onboard estimate (a sensor lost or refused, app::NavInput::degraded()) holds at
// once, with its reason; the data is still usable, so the hold never becomes a motor stop on
// its own, and a later loss of data still follows the timeouts.
TEST(FailsafeTest, DegradedNavigationHoldsAtOnceAndKeepsFlying) {
  Failsafe fs;
  std::uint64_t t = feed(fs, 0, 100, TickObservation{});
  TickObservation degraded;
  degraded.nav_degraded = true;
  EXPECT_EQ(fs.update(t, degraded), Level::kHold);
  ASSERT_EQ(fs.transitions(), 1u);
  EXPECT_EQ(fs.transition(0).reason, Reason::kNavDegraded);
  EXPECT_EQ(fs.transition(0).tick, t);
  EXPECT_EQ(name(Reason::kNavDegraded), "nav_degraded");
  t = feed(fs, t + 1, 2000, degraded);
  t = feed(fs, t, 2000, TickObservation{});  // healthy again: the hold is latched
  EXPECT_EQ(fs.level(), Level::kHold);
  EXPECT_EQ(fs.transitions(), 1u);
  const FailsafeLimits lim;
  feed(fs, t, lim.hold_blind_ticks + 1, sensor(Reason::kSensorMissing));
  EXPECT_EQ(fs.level(), Level::kMotorStop);
  EXPECT_EQ(fs.transition(1).reason, Reason::kSensorMissing);
}
