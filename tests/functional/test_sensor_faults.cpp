// The faults of the plant's sensor models flown on real sensors (issue 22; docs/faults.md,
// "Faults of the sensors"): for each kind, through the fault campaign's own flights
// (tools/lib/faults/fault_campaign.hpp, the rows of the documented table, fewer seeds), whether
// the EKF flagged it and when, what the failsafe did, and that no flight diverged silently:
// every flight either tracks within a bound of its fault-free flight, or the failsafe engaged.
#include "tools/lib/faults/fault_campaign.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace windhover::tools {
namespace {

constexpr unsigned kSeeds = 5;  // the table's seeds: these are its rows

/// One trajectory (the default helical lemniscate), nominal, payload step, 15 s.
FaultTrajectoryResult fly(const std::string& sensors, const std::vector<std::string>& faults) {
  FaultCampaignConfig cfg;
  cfg.trajectories = {"helical-lemniscate"};
  cfg.faults = faults;
  cfg.seeds = kSeeds;
  cfg.sensors = sensors;
  FaultTrajectoryResult out;
  const std::uint64_t bad = run_fault_campaign(cfg, [&](const FaultTrajectoryResult& t) { out = t; });
  EXPECT_EQ(bad, 0u);  // nothing non-finite or out of range left the firmware
  return out;
}

const FaultCaseStats& row(const FaultTrajectoryResult& t, const std::string& fault) {
  for (const FaultCaseStats& c : t.cases) {
    if (c.fault == fault) return c;
  }
  ADD_FAILURE() << "no row " << fault;
  return t.cases.front();
}

double mse_ratio(const FaultTrajectoryResult& t, const FaultCaseStats& c) {
  return (c.mse_t_sum / static_cast<double>(c.runs)) / (t.cases[0].mse_t_sum / static_cast<double>(t.cases[0].runs));
}

bool has_flag(const FaultCaseStats& c, const char* flag) {
  return nav_flag_names(c.flags_seen).find(flag) != std::string::npos;
}

/// No flight diverges silently: a case either engaged the failsafe in every seed, or in none and
/// tracked within `bound` of the fault-free flight.
void expect_never_silent(const FaultTrajectoryResult& t, double bound) {
  for (const FaultCaseStats& c : t.cases) {
    SCOPED_TRACE(c.fault);
    if (c.engaged == c.runs) continue;
    EXPECT_EQ(c.engaged, 0u);
    EXPECT_LE(mse_ratio(t, c), bound);
  }
}

}  // namespace

TEST(SensorFaultFlight, GnssProfile) {
  const FaultTrajectoryResult t =
      fly("gnss", {"gnss-outage@5-10", "baro-step:5@5-15", "baro-step:0.5@5-15", "mag-interference:0.3@5-15",
                   "mag-interference:0.05@5-15", "imu-bias-jump:gx:0.05@5-15", "imu-bias-jump:gz:0.05@5-15",
                   "imu-bias-jump:az:0.5@5-15", "gyro-stuck:x@5-15", "gyro-stuck:z@5-15"});
  ASSERT_EQ(t.cases.size(), 11u);
  const FaultCaseStats& clean = t.cases[0];
  EXPECT_EQ(clean.flagged, 0u);
  EXPECT_EQ(clean.engaged, 0u);
  expect_never_silent(t, 1.10);
  {
    // No position for 2 s after the last fix's time of validity (4.68 s): hold, a descent to the
    // ground at a walking pace, never a motor stop.
    const FaultCaseStats& c = row(t, "gnss-outage@5-10");
    EXPECT_EQ(c.flagged, c.runs);
    EXPECT_EQ(nav_flag_names(c.flags_seen), "pos_timeout");
    EXPECT_GE(c.flag_delay_min_s, 1.6);
    EXPECT_LE(c.flag_delay_max_s, 1.8);
    EXPECT_EQ(c.engaged, c.runs);
    EXPECT_EQ(c.reasons, "nav_degraded");
    EXPECT_EQ(c.motor_stops, 0u);
    EXPECT_EQ(c.touched, c.runs);
    EXPECT_LT(c.touchdown_max_mps, 4.0);
  }
  for (const char* fault : {"baro-step:5@5-15", "mag-interference:0.3@5-15"}) {
    // Gated, flagged within half a second, flown on without the sensor: no failsafe, tracking
    // as without the fault.
    SCOPED_TRACE(fault);
    const FaultCaseStats& c = row(t, fault);
    EXPECT_EQ(c.flagged, c.runs);
    EXPECT_EQ(nav_flag_names(c.flags_seen), std::string(fault[0] == 'b' ? "rej_baro" : "rej_mag"));
    EXPECT_LE(c.flag_delay_max_s, 0.5);
    EXPECT_EQ(c.engaged, 0u);
    EXPECT_LE(mse_ratio(t, c), 1.02);
  }
  for (const char* fault : {"baro-step:0.5@5-15", "imu-bias-jump:gz:0.05@5-15", "imu-bias-jump:az:0.5@5-15"}) {
    // Inside the gates: absorbed (the baro and accelerometer bias states, the yaw by the
    // magnetometer), nothing flagged.
    SCOPED_TRACE(fault);
    const FaultCaseStats& c = row(t, fault);
    EXPECT_EQ(c.flagged, 0u);
    EXPECT_EQ(c.engaged, 0u);
    EXPECT_LE(mse_ratio(t, c), 1.10);
    EXPECT_LE(c.nav_pos_max_m, 2.0);
  }
  {
    // Small interference passes the gate and turns the heading: undetected, tracking unharmed,
    // the attitude estimate off by up to 20 deg (the stated limit of a single magnetometer).
    const FaultCaseStats& c = row(t, "mag-interference:0.05@5-15");
    EXPECT_EQ(c.flagged, 0u);
    EXPECT_EQ(c.engaged, 0u);
    EXPECT_LE(mse_ratio(t, c), 1.05);
    EXPECT_GT(c.nav_att_max_deg, 2.0 * clean.nav_att_max_deg);
    EXPECT_LT(c.nav_att_max_deg, 20.0);
  }
  {
    // A 3 deg/s roll-gyro bias jump: the GNSS velocity and position drift out of the gates
    // within seconds; the failsafe holds, no motor stop.
    const FaultCaseStats& c = row(t, "imu-bias-jump:gx:0.05@5-15");
    EXPECT_EQ(c.flagged, c.runs);
    EXPECT_TRUE(has_flag(c, "rej_gnss"));
    EXPECT_EQ(c.engaged, c.runs);
    EXPECT_EQ(c.reasons, "nav_degraded");
    EXPECT_EQ(c.motor_stops, 0u);
    EXPECT_LE(mse_ratio(t, c), 1.5);
  }
  for (const char* fault : {"gyro-stuck:x@5-15", "gyro-stuck:z@5-15"}) {
    // A stuck gyro axis tumbles the estimate: flagged within 1.5 s; the barometer and the
    // magnetometer (and GNSS) refused, two at once make it unfit: the failsafe goes blind and
    // stops the motors.
    SCOPED_TRACE(fault);
    const FaultCaseStats& c = row(t, fault);
    EXPECT_EQ(c.flagged, c.runs);
    EXPECT_LE(c.flag_delay_max_s, 1.5);
    EXPECT_TRUE(has_flag(c, "rej_baro") && has_flag(c, "rej_mag"));
    EXPECT_EQ(c.engaged, c.runs);
    EXPECT_EQ(c.motor_stops, c.runs);
    EXPECT_LE(c.engage_delay_max_s, 5.0);
  }
}

TEST(SensorFaultFlight, MocapProfile) {
  const FaultTrajectoryResult t = fly("mocap", {"imu-bias-jump:gx:0.05@5-15", "imu-bias-jump:gz:0.05@5-15",
                                                "imu-bias-jump:az:0.5@5-15", "gyro-stuck:x@5-15", "gyro-stuck:z@5-15"});
  ASSERT_EQ(t.cases.size(), 6u);
  EXPECT_EQ(t.cases[0].flagged, 0u);
  expect_never_silent(t, 1.02);
  for (const char* fault : {"imu-bias-jump:gx:0.05@5-15", "imu-bias-jump:gz:0.05@5-15"}) {
    // The 100 Hz attitude of the cameras pins the attitude; the gyro bias states absorb the jump.
    SCOPED_TRACE(fault);
    const FaultCaseStats& c = row(t, fault);
    EXPECT_EQ(c.flagged, 0u);
    EXPECT_EQ(c.engaged, 0u);
    EXPECT_LE(c.nav_att_max_deg, 2.0);
  }
  {
    // The accelerometer's jump pulls the position out of the 2 mm gate faster than its bias
    // state follows: mocap refused for good, hold on the dead-reckoned estimate.
    const FaultCaseStats& c = row(t, "imu-bias-jump:az:0.5@5-15");
    EXPECT_EQ(c.flagged, c.runs);
    EXPECT_TRUE(has_flag(c, "rej_mocap"));
    EXPECT_LE(c.flag_delay_max_s, 0.6);
    EXPECT_EQ(c.engaged, c.runs);
    EXPECT_EQ(c.reasons, "nav_degraded");
    EXPECT_EQ(c.motor_stops, 0u);
  }
  for (const char* fault : {"gyro-stuck:x@5-15", "gyro-stuck:z@5-15"}) {
    // Detected within 0.8 s (the cameras' attitude refused), the failsafe holds at once.
    SCOPED_TRACE(fault);
    const FaultCaseStats& c = row(t, fault);
    EXPECT_EQ(c.flagged, c.runs);
    EXPECT_LE(c.flag_delay_max_s, 0.8);
    EXPECT_EQ(c.engaged, c.runs);
    EXPECT_LE(c.engage_delay_max_s, 0.8);
  }
}

}  // namespace windhover::tools
