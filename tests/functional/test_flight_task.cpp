// The flight task on a bus: what it does with good, corrupted, stale and missing sensor
// frames. Bad input costs the tick its command and is counted; nothing else changes.
#include "firmware/app/flight_task.hpp"

#include <gtest/gtest.h>

#include "firmware/can/dronecan.hpp"
#include "firmware/can/sensor_frames.hpp"
#include "hal/mem/memory_bus.hpp"
#include "hal/mem/sim_clock.hpp"

namespace windhover {
namespace {

class FlightTaskOnBus : public ::testing::Test {
 protected:
  FlightTaskOnBus() : bus_(clock_), sensor_port_(*bus_.attach()), fc_port_(*bus_.attach()),
                      esc_port_(*bus_.attach()), fc_(app::FlightConfig{}, fc_port_) {}

  can::SensorSample hovering() const {
    can::SensorSample s;
    s.pos_m = {0.0, 0.0, 20.0};
    return s;
  }

  std::array<hal::CanFrame, can::kSensorFrameCount> frames(std::uint8_t counter) const {
    std::array<hal::CanFrame, can::kSensorFrameCount> f;
    // One sample per counter value: the tick advances and the height moves a millimetre, so
    // consecutive snapshots are neither late nor frozen.
    can::SensorSample s = hovering();
    s.tick = counter;
    s.pos_m[2] += 1e-3 * counter;
    can::encode_sensor_frames(s, can::AliveCounter(counter), f);
    return f;
  }

  void send(const std::array<hal::CanFrame, can::kSensorFrameCount>& f) {
    for (const auto& x : f) ASSERT_EQ(sensor_port_.send(x), hal::SendStatus::kOk);
  }

  // RawCommands the ESC side received since the last call.
  int commands_seen() {
    int n = 0;
    hal::ReceivedFrame rf;
    while (esc_port_.receive(rf)) {
      can::dronecan::RawCommand cmd;
      can::dronecan::TransferInfo info;
      if (can::dronecan::decode_raw_command(rf.frame, cmd, info) == can::dronecan::Status::kOk) ++n;
    }
    return n;
  }

  hal::SimClock clock_;
  hal::MemoryBus bus_;
  hal::MemoryBus::Port& sensor_port_;
  hal::MemoryBus::Port& fc_port_;
  hal::MemoryBus::Port& esc_port_;
  app::FlightTask fc_;
};

TEST_F(FlightTaskOnBus, FirstSnapshotPrimesWithZeroCommandThenFlies) {
  send(frames(0));
  fc_.step();
  EXPECT_EQ(commands_seen(), 1);
  EXPECT_TRUE(fc_.telemetry().priming);
  for (double w : fc_.telemetry().omega_radps) EXPECT_EQ(w, 0.0);
  send(frames(1));
  fc_.step();
  EXPECT_EQ(commands_seen(), 1);
  EXPECT_FALSE(fc_.telemetry().priming);
  EXPECT_GT(fc_.telemetry().omega_radps[0], 100.0);  // about hover speed
  EXPECT_EQ(fc_.counters().snapshots, 2u);
}

// A corrupted frame is refused and counted, and costs its own two signals for one period
// (the receiver's hold rule, docs/can-protocol.md): the tick flies from the snapshot, but does
// not learn (the period's end acceleration was not measured). The same frame corrupted again
// the next tick would be two periods old: no snapshot, the tick commands the rotors from the
// predicted state (docs/failsafe.md), without learning or integrating.
TEST_F(FlightTaskOnBus, CorruptedFrameCostsItsSignalsThenTheTickNotItsCommand) {
  send(frames(0));
  fc_.step();
  commands_seen();
  auto bad = frames(1);
  bad[3].data[5] ^= 0x10;  // one bit of SENS_ACC_XY's payload
  send(bad);
  fc_.step();
  EXPECT_EQ(commands_seen(), 1);
  EXPECT_EQ(fc_.telemetry().source, safety::Source::kFresh);
  EXPECT_FALSE(fc_.telemetry().learned);
  EXPECT_EQ(fc_.counters().rejected_frames, 1u);
  EXPECT_EQ(fc_.counters().missed_snapshots, 0u);
  EXPECT_EQ(fc_.sensor_receiver().counters().partial_snapshots, 1u);
  auto bad2 = frames(2);
  bad2[3].data[5] ^= 0x10;
  send(bad2);
  fc_.step();
  EXPECT_EQ(commands_seen(), 1);
  EXPECT_EQ(fc_.telemetry().source, safety::Source::kPredicted);
  EXPECT_FALSE(fc_.telemetry().learned);
  EXPECT_EQ(fc_.counters().rejected_frames, 2u);
  EXPECT_EQ(fc_.counters().missed_snapshots, 1u);
  EXPECT_EQ(fc_.sensor_receiver().counters().held_too_old, 1u);
  // 0x103's counter now jumps by 3, beyond max_delta: E2E refuses it as out of sequence (and
  // resynchronises), so this tick is predicted too; the one after flies again.
  send(frames(3));
  fc_.step();
  EXPECT_EQ(commands_seen(), 1);
  EXPECT_EQ(fc_.telemetry().source, safety::Source::kPredicted);
  EXPECT_EQ(fc_.sensor_receiver().counters().wrong_sequence, 1u);
  send(frames(4));
  fc_.step();
  EXPECT_EQ(commands_seen(), 1);
  EXPECT_EQ(fc_.telemetry().source, safety::Source::kFresh);
  EXPECT_EQ(fc_.counters().snapshots, 3u);
}

TEST_F(FlightTaskOnBus, RepeatedSnapshotIsRejectedAsStale) {
  send(frames(0));
  fc_.step();
  send(frames(1));
  fc_.step();
  commands_seen();
  send(frames(1));  // the same counter again: a stale or replayed snapshot
  fc_.step();
  EXPECT_EQ(commands_seen(), 1);  // predicted
  EXPECT_EQ(fc_.telemetry().source, safety::Source::kPredicted);
  EXPECT_EQ(fc_.counters().rejected_frames, 8u);
  EXPECT_EQ(fc_.counters().missed_snapshots, 1u);
}

TEST_F(FlightTaskOnBus, NoSensorsNoCommand) {
  for (int k = 0; k < 5; ++k) fc_.step();
  EXPECT_EQ(commands_seen(), 0);
  EXPECT_EQ(fc_.counters().missed_snapshots, 5u);
  EXPECT_EQ(fc_.counters().snapshots, 0u);
}

TEST_F(FlightTaskOnBus, ForeignFramesAreCountedNotUsed) {
  hal::CanFrame junk;
  junk.id = 0x321;
  junk.len = 2;
  sensor_port_.send(junk);
  fc_.step();
  EXPECT_EQ(fc_.counters().foreign_frames, 1u);
  EXPECT_EQ(commands_seen(), 0);
}

}  // namespace
}  // namespace windhover
