// The fault injector: each kind on frames in each direction, windows, and repeatability.
#include "sitl/fault_injector.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "firmware/can/dronecan.hpp"
#include "firmware/can/sensor_frames.hpp"

using namespace windhover;
using sitl::FaultInjector;
using sitl::LinkDirection;

namespace {

sitl::FaultSpec spec(const char* text) {
  std::string err;
  auto f = sitl::parse_fault_spec(text, err);
  EXPECT_TRUE(f) << err;
  return f.value_or(sitl::FaultSpec{});
}

std::array<hal::CanFrame, can::kSensorFrameCount> snapshot(double k, std::uint8_t counter, std::uint32_t tick) {
  can::SensorSample s;
  s.pos_m = {k, 2 * k, 20 + k};
  s.vel_mps = {0.1 * k, 0.2, 0.3};
  s.att_rad = {0.01 * k, 0.02, 0.03};
  s.rate_radps = {0.1, 0.2, 0.3 * k};
  s.tick = tick;
  std::array<hal::CanFrame, can::kSensorFrameCount> f{};
  can::encode_sensor_frames(s, can::AliveCounter(counter), f);
  return f;
}

hal::CanFrame command(std::uint8_t tid) {
  hal::CanFrame f;
  const std::array<std::int16_t, 4> cmd{100, 200, 300, 400};
  can::dronecan::encode_raw_command(cmd, 8, 10, tid, f);
  return f;
}

std::vector<hal::CanFrame> drain(FaultInjector& inj, LinkDirection d, std::uint64_t t_us) {
  std::vector<hal::CanFrame> out;
  hal::CanFrame f;
  while (inj.release(d, t_us, f)) out.push_back(f);
  return out;
}

}  // namespace

TEST(FaultInjectorTest, NoFaultsPassEverythingInOrder) {
  FaultInjector inj({}, 1);
  const auto s = snapshot(1.0, 3, 7);
  for (const auto& f : s) inj.offer(f, LinkDirection::kToFlightController, 0);
  const auto out = drain(inj, LinkDirection::kToFlightController, 0);
  ASSERT_EQ(out.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(out[i].id, s[i].id);
  EXPECT_TRUE(drain(inj, LinkDirection::kToPlant, 0).empty());
}

TEST(FaultInjectorTest, DropIsSeededAndNearItsProbability) {
  auto run = [](std::uint64_t seed) {
    FaultInjector inj({spec("drop:0.1")}, seed);
    std::vector<bool> kept;
    for (int i = 0; i < 20000; ++i) {
      inj.offer(command(static_cast<std::uint8_t>(i % 32)), LinkDirection::kToPlant, 0);
      kept.push_back(!drain(inj, LinkDirection::kToPlant, 0).empty());
    }
    return kept;
  };
  const auto a = run(1);
  EXPECT_EQ(a, run(1)) << "same seed, same losses";
  EXPECT_NE(a, run(2));
  std::size_t lost = 0;
  for (const bool k : a) lost += k ? 0 : 1;
  EXPECT_NEAR(static_cast<double>(lost) / 20000.0, 0.1, 0.01);
}

TEST(FaultInjectorTest, BurstOnlyInsideItsWindow) {
  FaultInjector inj({spec("burst@5-5.2")}, 1);
  for (const std::uint64_t t : {4'990'000u, 5'000'000u, 5'190'000u, 5'200'000u}) {
    inj.offer(command(0), LinkDirection::kToPlant, t);
    const bool passed = !drain(inj, LinkDirection::kToPlant, t).empty();
    EXPECT_EQ(passed, t < 5'000'000u || t >= 5'200'000u) << t;
  }
}

TEST(FaultInjectorTest, DelayHoldsFramesBack) {
  FaultInjector inj({spec("delay:15")}, 1);
  inj.offer(command(0), LinkDirection::kToPlant, 1000);
  EXPECT_TRUE(drain(inj, LinkDirection::kToPlant, 15'999).empty());
  EXPECT_EQ(drain(inj, LinkDirection::kToPlant, 16'000).size(), 1u);
}

TEST(FaultInjectorTest, DuplicateAndReorder) {
  FaultInjector dup({spec("duplicate:1")}, 1);
  dup.offer(command(1), LinkDirection::kToPlant, 0);
  EXPECT_EQ(drain(dup, LinkDirection::kToPlant, 0).size(), 2u);
  FaultInjector re({spec("reorder:1@0-0.001")}, 1);
  re.offer(command(1), LinkDirection::kToPlant, 0);     // held
  EXPECT_TRUE(drain(re, LinkDirection::kToPlant, 0).empty());
  re.offer(command(2), LinkDirection::kToPlant, 5000);  // outside the window: passes, then 1
  const auto out = drain(re, LinkDirection::kToPlant, 5000);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].data[out[0].len - 1] & 31u, 2u);
  EXPECT_EQ(out[1].data[out[1].len - 1] & 31u, 1u);
}

TEST(FaultInjectorTest, BitflipBreaksTheSensorFramesCrc) {
  FaultInjector inj({spec("bitflip:1")}, 3);
  can::SensorReceiver rx;
  for (const auto& f : snapshot(1.0, 0, 0)) inj.offer(f, LinkDirection::kToFlightController, 0);
  for (const auto& f : drain(inj, LinkDirection::kToFlightController, 0)) rx.on_frame(f);
  EXPECT_EQ(rx.counters().bad_crc, 8u);
  EXPECT_EQ(inj.counters().bitflips, 8u);
}

TEST(FaultInjectorTest, FreezeKeepsValuesButCountersAndTickAdvance) {
  FaultInjector inj({spec("freeze@1-2")}, 1);
  can::SensorReceiver rx;
  can::SensorSample first, later;
  for (std::uint32_t k = 0; k < 5; ++k) {
    const std::uint64_t t = 1'000'000u + k * 10'000u;
    for (const auto& f : snapshot(0.1 * k, static_cast<std::uint8_t>(k), 100 + k)) {
      inj.offer(f, LinkDirection::kToFlightController, t);
    }
    for (const auto& f : drain(inj, LinkDirection::kToFlightController, t)) rx.on_frame(f);
    ASSERT_TRUE(rx.take(k == 0 ? first : later)) << "frozen frames still pass the E2E checks";
  }
  EXPECT_EQ(later.pos_m, first.pos_m);
  EXPECT_EQ(later.rate_radps, first.rate_radps);
  EXPECT_EQ(later.tick, 104u);
  EXPECT_EQ(inj.counters().frozen, 4u * 8u);
}

TEST(FaultInjectorTest, SensorBiasShiftsOneSignal) {
  FaultInjector inj({spec("sensor-bias:z:0.5")}, 1);
  can::SensorReceiver clean, biased;
  const auto s = snapshot(1.0, 0, 0);
  for (const auto& f : s) {
    clean.on_frame(f);
    inj.offer(f, LinkDirection::kToFlightController, 0);
  }
  for (const auto& f : drain(inj, LinkDirection::kToFlightController, 0)) biased.on_frame(f);
  can::SensorSample a, b;
  ASSERT_TRUE(clean.take(a));
  ASSERT_TRUE(biased.take(b));
  EXPECT_NEAR(b.pos_m[2] - a.pos_m[2], 0.5, 1e-4);
  EXPECT_EQ(b.pos_m[0], a.pos_m[0]);
  EXPECT_EQ(b.vel_mps, a.vel_mps);
}

TEST(FaultInjectorTest, EscLinkDropsOnlyRotorCommands) {
  FaultInjector inj({spec("esc-link")}, 1);
  inj.offer(command(0), LinkDirection::kToPlant, 0);
  hal::CanFrame ns;
  can::dronecan::NodeStatus status;
  can::dronecan::encode_node_status(status, 16, 10, 0, ns);
  inj.offer(ns, LinkDirection::kToPlant, 0);
  for (const auto& f : snapshot(1.0, 0, 0)) inj.offer(f, LinkDirection::kToFlightController, 0);
  const auto to_plant = drain(inj, LinkDirection::kToPlant, 0);
  ASSERT_EQ(to_plant.size(), 1u);
  EXPECT_EQ(to_plant[0].id, ns.id);
  EXPECT_EQ(drain(inj, LinkDirection::kToFlightController, 0).size(), 8u);
}
