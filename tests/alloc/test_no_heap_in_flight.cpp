// Zero heap allocations from the end of init through 10 000+ ticks of a flight with online
// learning: the flight task (all three neural estimators online, payload and wind) and the
// plant on the in-memory bus, every allocation of the process counted.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "firmware/app/flight_task.hpp"
#include "hal/mem/memory_bus.hpp"
#include "hal/mem/sim_clock.hpp"
#include "tests/alloc/counting_allocator.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"

namespace {

using namespace windhover;

void* volatile g_sink = nullptr;  // keeps the compiler from eliding the allocations below

TEST(AllocationCounter, SeesAllocationsWhileArmed) {
  // The counter itself must be able to fail the test below.
  test::arm_allocation_counter();
  auto p = std::make_unique<int>(3);
  g_sink = p.get();
  std::vector<double> v(10);
  g_sink = v.data();
  g_sink = std::malloc(16);
  test::disarm_allocation_counter();
  std::free(g_sink);
  EXPECT_EQ(test::counted_allocations(), 3u);
}

TEST(NoHeapInFlight, TenThousandTicksOfOnlineLearningAllocateNothing) {
  tools::Scenario sc;
  sc.payload = sitl::PayloadProfile::kSine;
  sc.wind = sitl::WindProfile::kStep;
  sc.estimator = estimation::Mode::kNeuro;
  sc.seed = 3;

  // Init: everything that may allocate (the plant rig, the bus, the flight task).
  hal::SimClock clock;
  hal::MemoryBus bus(clock);
  hal::MemoryBus::Port* plant_port = bus.attach();
  hal::MemoryBus::Port* fc_port = bus.attach();
  tools::PlantRig rig(sc);
  sitl::PlantNode node(rig.plant(), *plant_port, /*publish_truth=*/true);
  auto fc = std::make_unique<app::FlightTask>(tools::flight_config(sc), *fc_port);

  constexpr std::uint64_t kTicks = 10'800;  // 108 s: > 10 000 ticks after the networks are up
  constexpr std::uint64_t kPeriod_us = 10'000;
  std::uint64_t non_finite = 0;
  test::arm_allocation_counter();
  for (std::uint64_t k = 0; k < kTicks; ++k) {
    clock.set_us(k * kPeriod_us);
    node.publish();
    fc->step();
    for (double w : fc->telemetry().omega_radps) non_finite += std::isfinite(w) ? 0u : 1u;
    node.receive();
    node.advance(clock.now_us());
  }
  test::disarm_allocation_counter();

  EXPECT_EQ(test::counted_allocations(), 0u);
  EXPECT_EQ(non_finite, 0u);
  // The loop really learnt online all along: all three networks trained and stepping.
  const estimation::BankCounters c = fc->estimator().bank().snapshot_counters();
  EXPECT_EQ(c.mass.offline_trainings, 1u);
  EXPECT_GE(c.mass.online_steps, 10'000u);
  EXPECT_GE(c.dist_x.online_steps, 10'000u);
  EXPECT_GE(c.dist_y.online_steps, 10'000u);
  EXPECT_EQ(fc->counters().snapshots, kTicks);
}

// The two entry points with a learning that falls behind (one period's learning every third
// tick: the hand-off queue fills, periods are dropped): nothing allocated either.
TEST(NoHeapInFlight, ControlAndLearningPartsFallingBehindAllocateNothing) {
  tools::Scenario sc;
  sc.payload = sitl::PayloadProfile::kStep;
  sc.wind = sitl::WindProfile::kStep;
  sc.estimator = estimation::Mode::kNeuro;
  sc.seed = 5;
  hal::SimClock clock;
  hal::MemoryBus bus(clock);
  hal::MemoryBus::Port* plant_port = bus.attach();
  hal::MemoryBus::Port* fc_port = bus.attach();
  tools::PlantRig rig(sc);
  sitl::PlantNode node(rig.plant(), *plant_port, /*publish_truth=*/false);
  auto fc = std::make_unique<app::FlightTask>(tools::flight_config(sc), *fc_port);

  constexpr std::uint64_t kTicks = 3'000;
  test::arm_allocation_counter();
  for (std::uint64_t k = 0; k < kTicks; ++k) {
    clock.set_us(k * 10'000u);
    node.publish();
    fc->control_part();
    if (k % 3 == 2) (void)fc->learning_part();
    node.receive();
    node.advance(clock.now_us());
  }
  test::disarm_allocation_counter();

  EXPECT_EQ(test::counted_allocations(), 0u);
  EXPECT_GT(fc->counters().learning_dropped, 0u);
  EXPECT_EQ(fc->counters().snapshots, kTicks);
}

// The same on real sensors (gnss: RawIMU, Fix2, StaticPressure, MagneticFieldStrength2 over the
// bus, reassembled and fused by the flight task's EKF; firmware/app/nav_input.*): nothing
// allocated after init, on either side of the bus.
TEST(NoHeapInFlight, RealSensorsThroughTheEkfAllocateNothing) {
  tools::Scenario sc;
  sc.estimator = estimation::Mode::kNeuro;
  sc.sensors = sitl::sensor_profile_params(sitl::SensorProfile::kGnss);
  hal::SimClock clock;
  hal::MemoryBus bus(clock);
  hal::MemoryBus::Port* plant_port = bus.attach();
  hal::MemoryBus::Port* fc_port = bus.attach();
  tools::PlantRig rig(sc);
  sitl::PlantNode node(rig.plant(), *plant_port, /*publish_truth=*/true);
  auto fc = std::make_unique<app::FlightTask>(tools::flight_config(sc), *fc_port);

  constexpr std::uint64_t kTicks = 3'000;
  test::arm_allocation_counter();
  for (std::uint64_t k = 0; k < kTicks; ++k) {
    clock.set_us(k * 10'000u);
    node.publish();
    fc->step();
    node.receive();
    node.advance(clock.now_us());
  }
  test::disarm_allocation_counter();

  EXPECT_EQ(test::counted_allocations(), 0u);
  EXPECT_EQ(fc->counters().snapshots, kTicks - 1u) << "every tick but the first on the EKF";
  EXPECT_TRUE(fc->nav().ekf().health().healthy());
  EXPECT_GT(fc->nav().ekf().counters().sensor[static_cast<int>(nav::Sensor::gnss)].fused, 100u);
}

}  // namespace
