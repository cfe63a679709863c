// What the plant does with late, duplicated and reordered rotor commands.
#include "sitl/plant_node.hpp"

#include <gtest/gtest.h>

#include "firmware/can/dronecan.hpp"
#include "hal/mem/memory_bus.hpp"
#include "hal/mem/sim_clock.hpp"
#include "sitl/wind.hpp"

using namespace windhover;

namespace {

struct Rig {
  hal::SimClock clock;
  hal::MemoryBus bus{clock};
  hal::MemoryBus::Port* plant_port = bus.attach();
  hal::MemoryBus::Port* fc_port = bus.attach();
  sitl::CalmAir air;
  sitl::Plant plant{sitl::PlantConfig{}, air};
  sitl::PlantNode node{plant, *plant_port, false};

  void send(std::int16_t value, std::uint8_t tid) {
    hal::CanFrame f;
    const std::array<std::int16_t, 4> cmd{value, value, value, value};
    ASSERT_EQ(can::dronecan::encode_raw_command(cmd, 8, 10, tid, f), can::dronecan::Status::kOk);
    fc_port->send(f);
  }
  double omega() { return node.escs().commands() == 0 ? 0.0 : plant.rotor_speeds()[0]; }
  void tick() {
    node.receive();
    node.advance(clock.now_us());
    clock.set_us(clock.now_us() + 10'000);
  }
};

}  // namespace

TEST(PlantNodeCommands, DuplicateAndOvertakenCommandsAreDropped) {
  Rig r;
  r.send(1000, 5);
  r.tick();
  const double w1000 = r.plant.rotor_speeds()[0];
  r.send(1000, 5);  // duplicate
  r.send(3000, 7);
  r.send(2000, 6);  // overtaken by 7
  r.tick();
  EXPECT_EQ(r.node.counters().commands, 2u);
  EXPECT_EQ(r.node.counters().stale_commands, 2u);
  EXPECT_GT(r.plant.rotor_speeds()[0], w1000);  // the newest (3000) applies
  // Transfer IDs wrap at 32: 7 -> 20 -> 31 -> 0 is always ahead.
  for (const std::uint8_t tid : {std::uint8_t{20}, std::uint8_t{31}, std::uint8_t{0}}) {
    r.send(100, tid);
    r.tick();
  }
  EXPECT_EQ(r.node.counters().stale_commands, 2u);
  EXPECT_EQ(r.node.counters().commands, 5u);
}

TEST(PlantNodeCommands, LateCommandAppliesFromTheNextPeriod) {
  Rig r;
  r.send(1000, 0);
  r.tick();
  const double before = r.plant.rotor_speeds()[0];
  r.tick();  // this period's command is late: the last one holds
  EXPECT_EQ(r.plant.rotor_speeds()[0], before);
  r.send(4000, 1);  // arrives now, applies to the period now starting
  r.tick();
  EXPECT_GT(r.plant.rotor_speeds()[0], before);
}

TEST(PlantNodeCommands, AfterTheEscTimeoutAnyTransferIdIsAccepted) {
  Rig r;
  r.send(1000, 20);
  r.tick();
  for (int i = 0; i < 25; ++i) r.tick();  // 250 ms silence: the ESCs stopped the motors
  EXPECT_TRUE(r.node.escs().timed_out());
  r.send(1000, 0);  // a restarted sender: 0 is "behind" 20, but the old transfer expired
  r.tick();
  EXPECT_EQ(r.node.counters().stale_commands, 0u);
  EXPECT_FALSE(r.node.escs().timed_out());
}
