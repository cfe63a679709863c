// --fault SPEC parser: every kind, windows, the canonical text, and a corpus of bad specs that
// must each be refused with a message naming what is wrong.
#include "sitl/fault_spec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace windhover::sitl;

TEST(FaultSpecTest, ParsesEveryKind) {
  std::string err;
  auto d = parse_fault_spec("drop:0.1", err);
  ASSERT_TRUE(d) << err;
  EXPECT_EQ(d->kind, FaultKind::kDrop);
  EXPECT_DOUBLE_EQ(d->probability, 0.1);
  EXPECT_TRUE(d->active(0.0));
  EXPECT_TRUE(d->active(1e9));
  auto b = parse_fault_spec("burst@5-5.2", err);
  ASSERT_TRUE(b) << err;
  EXPECT_EQ(b->kind, FaultKind::kBurst);
  EXPECT_FALSE(b->active(4.99));
  EXPECT_TRUE(b->active(5.0));
  EXPECT_TRUE(b->active(5.19));
  EXPECT_FALSE(b->active(5.2));
  auto dl = parse_fault_spec("delay:15", err);
  ASSERT_TRUE(dl) << err;
  EXPECT_DOUBLE_EQ(dl->delay_ms, 15.0);
  EXPECT_EQ(parse_fault_spec("duplicate:0.5", err)->kind, FaultKind::kDuplicate);
  EXPECT_EQ(parse_fault_spec("reorder:1", err)->kind, FaultKind::kReorder);
  EXPECT_EQ(parse_fault_spec("bitflip:0", err)->kind, FaultKind::kBitflip);
  EXPECT_EQ(parse_fault_spec("freeze@6-15", err)->kind, FaultKind::kFreeze);
  EXPECT_EQ(parse_fault_spec("esc-link@1-2", err)->kind, FaultKind::kEscLink);
  auto sb = parse_fault_spec("sensor-bias:z:-0.5", err);
  ASSERT_TRUE(sb) << err;
  EXPECT_EQ(sb->kind, FaultKind::kSensorBias);
  EXPECT_EQ(sensor_signal_name(sb->signal), "pos_z");
  EXPECT_DOUBLE_EQ(sb->bias, -0.5);
  auto r = parse_fault_spec("sensor-bias:rate_r:0.1", err);
  ASSERT_TRUE(r) << err;
  EXPECT_EQ(r->signal, 14u);
}

TEST(FaultSpecTest, ParsesTheSensorModelKinds) {
  std::string err;
  const auto g = parse_fault_spec("gnss-outage@5-10", err);
  ASSERT_TRUE(g) << err;
  EXPECT_EQ(g->kind, FaultKind::kGnssOutage);
  EXPECT_TRUE(is_sensor_model_fault(g->kind));
  EXPECT_FALSE(is_sensor_model_fault(FaultKind::kFreeze));
  const auto j = parse_fault_spec("imu-bias-jump:gz:-0.05", err);
  ASSERT_TRUE(j) << err;
  EXPECT_EQ(j->kind, FaultKind::kImuBiasJump);
  EXPECT_EQ(j->axis, 2u);
  EXPECT_DOUBLE_EQ(j->bias, -0.05);
  EXPECT_EQ(parse_fault_spec("imu-bias-jump:ax:0.5", err)->axis, 3u);
  EXPECT_EQ(imu_axis_name(5), "az");
  EXPECT_EQ(imu_axis_name(6), "");
  const auto st = parse_fault_spec("gyro-stuck:z@6-7", err);
  ASSERT_TRUE(st) << err;
  EXPECT_EQ(st->kind, FaultKind::kGyroStuck);
  EXPECT_EQ(st->axis, 2u);
  EXPECT_TRUE(st->active(6.5));
  EXPECT_FALSE(st->active(7.0));
  const auto b = parse_fault_spec("baro-step:-2.5", err);
  ASSERT_TRUE(b) << err;
  EXPECT_EQ(b->kind, FaultKind::kBaroStep);
  EXPECT_DOUBLE_EQ(b->bias, -2.5);
  const auto m = parse_fault_spec("mag-interference:0.3", err);
  ASSERT_TRUE(m) << err;
  EXPECT_EQ(m->kind, FaultKind::kMagInterference);
  EXPECT_DOUBLE_EQ(m->bias, 0.3);
  // The help's grammar lists them, from the same table as the parser.
  const std::string syntax = fault_kinds_syntax();
  for (const char* k : {"gnss-outage", "imu-bias-jump:AXIS:VALUE", "gyro-stuck:AXIS", "baro-step:METRES",
                        "mag-interference:GAUSS"}) {
    EXPECT_NE(syntax.find(k), std::string::npos) << k;
  }
}

TEST(FaultSpecTest, SensorSignalsAreTheFifteenMeasurements) {
  EXPECT_EQ(sensor_signal_name(0), "pos_x");
  EXPECT_EQ(sensor_signal_name(1), "pos_y");
  EXPECT_EQ(sensor_signal_name(2), "pos_z");
  EXPECT_EQ(sensor_signal_name(3), "vel_z");
  EXPECT_EQ(sensor_signal_name(14), "rate_r");
  EXPECT_EQ(sensor_signal_name(15), "");
}

TEST(FaultSpecTest, CanonicalTextRoundTrips) {
  for (const char* text : {"drop:0.1", "burst@5-5.2", "delay:15", "duplicate:0.25@1-2", "reorder:0.5",
                           "bitflip:0.01", "freeze@6-15", "esc-link@0-1", "sensor-bias:pos_x:0.5@3-4",
                           "gnss-outage@5-10", "imu-bias-jump:gx:0.05@5-15", "imu-bias-jump:az:-0.5",
                           "gyro-stuck:y@1-2", "baro-step:5@5-15", "mag-interference:0.3@5-15"}) {
    std::string err;
    const auto f = parse_fault_spec(text, err);
    ASSERT_TRUE(f) << text << ": " << err;
    EXPECT_EQ(to_string(*f), text);
    const auto again = parse_fault_spec(to_string(*f), err);
    ASSERT_TRUE(again);
    EXPECT_EQ(to_string(*again), text);
  }
}

TEST(FaultSpecTest, BadSpecsAreRefusedWithAReason) {
  struct Bad {
    const char* spec;
    const char* says;  // part of the message
  };
  const Bad corpus[] = {
      {"", "empty"},
      {"drop", "takes 1 argument"},
      {"drop:", "is not a number"},
      {"drop:abc", "is not a number"},
      {"drop:nan", "is not a number"},
      {"drop:inf", "is not a number"},
      {"drop:-0.1", "in [0, 1]"},
      {"drop:1.5", "in [0, 1]"},
      {"drop:0.1:2", "takes 1 argument"},
      {"drop:0.1x", "is not a number"},
      {"drop: 0.1", "is not a number"},
      {"burst:0.5", "takes 0 argument"},
      {"freeze:1", "takes 0 argument"},
      {"delay:0", "milliseconds"},
      {"delay:-5", "milliseconds"},
      {"delay:1e99", "milliseconds"},
      {"sensor-bias", "takes 2 argument"},
      {"sensor-bias:z", "takes 2 argument"},
      {"sensor-bias:w:1", "unknown sensor signal"},
      {"sensor-bias:tick:1", "unknown sensor signal"},
      {"sensor-bias:z:x", "is not a number"},
      {"Drop:0.1", "unknown fault"},
      {"blackout", "unknown fault"},
      {"burst@", "not START-END"},
      {"burst@5", "not START-END"},
      {"burst@5-", "two numbers"},
      {"burst@-5", "two numbers"},
      {"burst@a-b", "two numbers"},
      {"burst@5-5", "after its start"},
      {"burst@6-5", "after its start"},
      {"burst@5-nan", "two numbers"},
      {"burst@0-inf", "two numbers"},
      {"burst@5-6@7-8", "two numbers"},
      {"@1-2", "unknown fault"},
      {"drop:0.1:::::", "too many"},
      {"drop\n:0.1", "unknown fault"},
      {"gnss-outage:1", "takes 0 argument"},
      {"imu-bias-jump:gx", "takes 2 argument"},
      {"imu-bias-jump:x:0.1", "unknown IMU axis"},
      {"imu-bias-jump:gw:0.1", "unknown IMU axis"},
      {"imu-bias-jump:gx:11", "within +-10 rad/s"},
      {"imu-bias-jump:az:-101", "within +-100 m/s^2"},
      {"imu-bias-jump:ay:nan", "is not a number"},
      {"gyro-stuck", "takes 1 argument"},
      {"gyro-stuck:gx", "unknown gyro axis"},
      {"gyro-stuck:x:1", "takes 1 argument"},
      {"baro-step", "takes 1 argument"},
      {"baro-step:1001", "metres"},
      {"baro-step:m", "metres"},
      {"mag-interference:11", "gauss"},
      {"mag-interference:inf", "gauss"},
  };
  for (const Bad& b : corpus) {
    std::string err;
    EXPECT_FALSE(parse_fault_spec(b.spec, err)) << "accepted '" << b.spec << "'";
    EXPECT_NE(err.find(b.says), std::string::npos) << "'" << b.spec << "' -> " << err;
    EXPECT_NE(err.find("bad fault"), std::string::npos) << err;
  }
}
