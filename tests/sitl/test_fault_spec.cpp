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
                           "bitflip:0.01", "freeze@6-15", "esc-link@0-1", "sensor-bias:pos_x:0.5@3-4"}) {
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
  };
  for (const Bad& b : corpus) {
    std::string err;
    EXPECT_FALSE(parse_fault_spec(b.spec, err)) << "accepted '" << b.spec << "'";
    EXPECT_NE(err.find(b.says), std::string::npos) << "'" << b.spec << "' -> " << err;
    EXPECT_NE(err.find("bad fault"), std::string::npos) << err;
  }
}
