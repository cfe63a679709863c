// Flights with injected faults (lockstep, in-memory bus): the vehicle keeps tracking through
// lost frames and short bursts; beyond the sensor timeout the failsafe engages within its
// documented time, reports each transition on the bus, and stops the motors after the blind
// hold; nothing out of range ever leaves the firmware; faults are repeatable by seed.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "firmware/can/status_frame.hpp"
#include "firmware/safety/failsafe.hpp"
#include "tools/lib/scenario/scenario.hpp"
#include "tools/lib/runner/summary.hpp"

namespace windhover {
namespace {

tools::Scenario with_faults(std::vector<std::string> specs, std::uint64_t seed = 1) {
  tools::Scenario sc;
  sc.seed = seed;
  for (const std::string& s : specs) {
    std::string err;
    auto f = sitl::parse_fault_spec(s, err);
    EXPECT_TRUE(f) << err;
    if (f) sc.faults.push_back(*f);
  }
  return sc;
}

// Every failsafe status frame on the bus, decoded.
struct StatusFrames final : hal::BusObserver {
  struct Seen {
    std::uint64_t t_us;
    can::FcStatus status;
  };
  std::vector<Seen> seen;
  std::uint64_t bad = 0;
  void on_frame(const hal::ReceivedFrame& rf, std::size_t) noexcept override {
    can::FcStatus st;
    std::uint8_t counter = 0;
    const can::RxStatus r = can::decode_fc_status(rf.frame, st, counter);
    if (r == can::RxStatus::kOkFirst) {
      seen.push_back({rf.timestamp_us, st});
    } else if (r != can::RxStatus::kUnknownId) {
      ++bad;
    }
  }
};

constexpr double kTs = 0.01;
// The documented engagement time: the first tick whose data is unusable plus the sensor
// timeout (25 ticks), i.e. within 260 ms of the fault's start.
constexpr double kEngageWithin_s = 0.26 + 1e-9;

}  // namespace

TEST(FaultFlightTest, NoFaultNoFailsafeAndNoStatusFrames) {
  StatusFrames frames;
  const tools::RunResult r = tools::run_scenario(tools::Scenario{}, nullptr, &frames);
  EXPECT_FALSE(r.failsafe.engaged());
  EXPECT_TRUE(frames.seen.empty());
  EXPECT_EQ(r.guard.fresh_ticks, 1500u);
  EXPECT_EQ(r.guard.predicted_ticks + r.guard.late_ticks, 0u);
  EXPECT_EQ(r.audit.commands, 1500u);
  EXPECT_EQ(r.audit.out_of_range, 0u);
}

TEST(FaultFlightTest, LostFramesAndShortBurstsKeepTracking) {
  const tools::RunResult clean = tools::run_scenario(tools::Scenario{});
  for (const char* spec : {"drop:0.1@0-15", "burst@5-5.2"}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE(std::string(spec) + " seed " + std::to_string(seed));
      const tools::Scenario sc = with_faults({spec}, seed);
      const tools::RunResult r = tools::run_scenario(sc);
      EXPECT_FALSE(r.failsafe.engaged());
      EXPECT_GT(r.guard.predicted_ticks, 0u);
      // Against the fault-free flight (seed only changes the losses here: no wind).
      EXPECT_LT(r.metrics.mse_t, 1.25 * clean.metrics.mse_t) << r.metrics.mse_t;
      EXPECT_LT(r.metrics.max_t, 1.25 * clean.metrics.max_t) << r.metrics.max_t;
      EXPECT_EQ(r.audit.out_of_range, 0u);
      EXPECT_EQ(r.audit.non_finite_outputs, 0u);
    }
  }
}

TEST(FaultFlightTest, SensorLossBeyondTheTimeoutHoldsThenStopsTheMotors) {
  struct Case {
    const char* spec;
    double start_s;
    safety::Reason reason;
  };
  for (const Case c : {Case{"burst@6-15", 6.0, safety::Reason::kSensorMissing},
                       Case{"freeze@6-15", 6.0, safety::Reason::kSensorFrozen},
                       Case{"bitflip:1@3-15", 3.0, safety::Reason::kSensorCrc},
                       Case{"drop:1@7.5-15", 7.5, safety::Reason::kSensorMissing}}) {
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      SCOPED_TRACE(std::string(c.spec) + " seed " + std::to_string(seed));
      StatusFrames frames;
      const tools::RunResult r = tools::run_scenario(with_faults({c.spec}, seed), nullptr, &frames);
      ASSERT_TRUE(r.failsafe.engaged());
      ASSERT_GE(r.failsafe.logged(), 2u);
      const safety::Transition& hold = r.failsafe.transition(0);
      const double engaged_s = static_cast<double>(hold.tick) * kTs;
      EXPECT_EQ(hold.to, safety::Level::kHold);
      EXPECT_EQ(hold.reason, c.reason);
      EXPECT_GT(engaged_s, c.start_s);
      EXPECT_LE(engaged_s - c.start_s, kEngageWithin_s) << engaged_s;
      const safety::Transition& stop = r.failsafe.transition(1);
      EXPECT_EQ(stop.to, safety::Level::kMotorStop);
      EXPECT_EQ(stop.tick - hold.tick, r.failsafe.limits().hold_blind_ticks);
      EXPECT_EQ(r.audit.out_of_range, 0u);
      // Each transition is on the bus, when the fault lets the flight task's frames through
      // (a burst or drop:1 loses the status frames too; a freeze does not).
      if (std::string(c.spec).rfind("freeze", 0) == 0) {
        ASSERT_GE(frames.seen.size(), 2u);
        EXPECT_EQ(frames.bad, 0u);
        EXPECT_EQ(frames.seen[0].status.level, static_cast<std::uint8_t>(safety::Level::kHold));
        EXPECT_EQ(frames.seen[0].status.reason, static_cast<std::uint8_t>(c.reason));
        EXPECT_EQ(frames.seen[0].status.transitions, 1u);
        EXPECT_EQ(frames.seen[0].status.at_tick, hold.tick);
        EXPECT_EQ(frames.seen[0].t_us, hold.tick * 10'000u);
        bool stop_seen = false;
        for (const auto& s : frames.seen) {
          if (s.status.level == static_cast<std::uint8_t>(safety::Level::kMotorStop)) {
            stop_seen = true;
            EXPECT_EQ(s.status.transitions, 2u);
            EXPECT_EQ(s.t_us, stop.tick * 10'000u);
            break;
          }
        }
        EXPECT_TRUE(stop_seen);
      }
    }
  }
}

TEST(FaultFlightTest, EscLinkLossStopsTheMotorsAtTheEscTimeout) {
  const tools::RunResult r = tools::run_scenario(with_faults({"esc-link@5-15"}));
  EXPECT_EQ(r.esc_timeouts, 1u);
  EXPECT_GT(r.metrics.max_t, 15.0);  // the vehicle falls, from about 20 m ...
  // ... to the ground (sitl/ground.hpp), where it comes to rest.
  EXPECT_TRUE(r.ground.landed);
  EXPECT_GT(r.ground.first_contact_s, 5.2);
  // The flight controller still sees its sensors: no failsafe while it falls. At rest on the
  // ground the noise-free sensors repeat the same snapshot every tick, which the guard takes
  // for frozen data: hold, then motor stop, for motors that are stopped already.
  ASSERT_GE(r.failsafe.logged(), 1u);
  EXPECT_EQ(r.failsafe.transition(0).reason, safety::Reason::kSensorFrozen);
  EXPECT_GT(static_cast<double>(r.failsafe.transition(0).tick) * kTs, r.ground.first_contact_s);
}

TEST(FaultFlightTest, SameSeedSameFlightOtherSeedOtherLosses) {
  const auto a = tools::run_json(with_faults({"drop:0.1", "duplicate:0.1"}, 4),
                                 tools::run_scenario(with_faults({"drop:0.1", "duplicate:0.1"}, 4)));
  const auto b = tools::run_json(with_faults({"drop:0.1", "duplicate:0.1"}, 4),
                                 tools::run_scenario(with_faults({"drop:0.1", "duplicate:0.1"}, 4)));
  EXPECT_EQ(a.dump(), b.dump());
  const auto c = tools::run_scenario(with_faults({"drop:0.1", "duplicate:0.1"}, 5));
  EXPECT_NE(a["fault_counters"]["dropped"].get<std::uint64_t>(), c.faults.dropped);
}

TEST(FaultFlightTest, JsonReportsTheFailsafe) {
  const tools::Scenario sc = with_faults({"burst@6-15"});
  const auto j = tools::run_json(sc, tools::run_scenario(sc));
  const auto& fs = j.at("failsafe");
  EXPECT_TRUE(fs.at("engaged").get<bool>());
  EXPECT_NEAR(fs.at("engaged_at_s").get<double>(), 6.25, 1e-9);
  EXPECT_EQ(fs.at("reason"), "sensor_missing");
  ASSERT_EQ(fs.at("transitions").size(), 2u);
  EXPECT_EQ(fs.at("transitions")[0].at("to"), "hold");
  EXPECT_EQ(fs.at("transitions")[1].at("to"), "motor_stop");
  EXPECT_EQ(j.at("faults")[0], "burst@6-15");
  const auto clean = tools::run_json(tools::Scenario{}, tools::run_scenario(tools::Scenario{}));
  EXPECT_FALSE(clean.at("failsafe").at("engaged").get<bool>());
  EXPECT_TRUE(clean.at("failsafe").at("engaged_at_s").is_null());
  EXPECT_EQ(clean.at("failsafe").at("reason"), "none");
  EXPECT_FALSE(clean.contains("faults"));
}

}  // namespace windhover

namespace windhover {
// Sensor data delayed by two ticks or more: every frame arrives whole, in sequence and fresh by
// its counters, so no sensor check sees it, but the attitude loop goes unstable and the vehicle
// tips over (MAX_T 1 390 m without the detector, nominal, 25 ms). The attitude failure detector
// stops the motors after 300 ms beyond 80 degrees; a 10 ms delay, or 30 ms from 3 s on (the
// loop tolerates it once the start's transient is over), keeps flying without a failsafe.
TEST(FaultFlightTest, DelayThatDestabilisesTheLoopStopsTheMotorsOnTheTilt) {
  for (const char* spec : {"delay:10", "delay:30@3-15"}) {
    EXPECT_FALSE(tools::run_scenario(with_faults({spec})).failsafe.engaged()) << spec;
  }
  for (const char* spec : {"delay:25", "delay:40"}) {
    SCOPED_TRACE(spec);
    const tools::RunResult r = tools::run_scenario(with_faults({spec}));
    ASSERT_TRUE(r.failsafe.engaged());
    ASSERT_GE(r.failsafe.logged(), 1u);
    const safety::Transition& t = r.failsafe.transition(0);
    EXPECT_EQ(t.to, safety::Level::kMotorStop);
    EXPECT_EQ(t.reason, safety::Reason::kAttitudeFailure);
    EXPECT_EQ(r.audit.out_of_range, 0u);
    EXPECT_EQ(r.audit.non_finite_outputs, 0u);
  }
}
}  // namespace windhover
