#include "hal/mem/memory_bus.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "hal/mem/sim_clock.hpp"

namespace windhover::hal {
namespace {

CanFrame frame(std::uint32_t id, std::uint8_t b0) {
  CanFrame f;
  f.id = id;
  f.len = 1;
  f.data[0] = b0;
  return f;
}

TEST(MemoryBus, DeliversToOthersNotToSenderWithTimestamp) {
  SimClock clock;
  MemoryBus bus(clock);
  auto* a = bus.attach();
  auto* b = bus.attach();
  auto* c = bus.attach();
  clock.set_us(1234);
  ASSERT_EQ(a->send(frame(0x100, 7)), SendStatus::kOk);
  ReceivedFrame rf;
  EXPECT_FALSE(a->receive(rf));
  ASSERT_TRUE(b->receive(rf));
  EXPECT_EQ(rf.frame, frame(0x100, 7));
  EXPECT_EQ(rf.timestamp_us, 1234u);
  ASSERT_TRUE(c->receive(rf));
  EXPECT_FALSE(c->receive(rf));
}

TEST(MemoryBus, FifoOrderAndOverflowCounted) {
  SimClock clock;
  MemoryBus bus(clock);
  auto* a = bus.attach();
  auto* b = bus.attach();
  for (std::size_t i = 0; i < MemoryBus::kQueueDepth + 3; ++i) {
    a->send(frame(0x100, static_cast<std::uint8_t>(i)));
  }
  EXPECT_EQ(b->rx_overflows(), 3u);
  ReceivedFrame rf;
  for (std::size_t i = 0; i < MemoryBus::kQueueDepth; ++i) {
    ASSERT_TRUE(b->receive(rf));
    EXPECT_EQ(rf.frame.data[0], static_cast<std::uint8_t>(i));
  }
  EXPECT_FALSE(b->receive(rf));
}

TEST(MemoryBus, ObserverSeesEveryFrameOnceInOrder) {
  struct Rec final : BusObserver {
    std::vector<std::pair<std::uint32_t, std::size_t>> seen;
    void on_frame(const ReceivedFrame& f, std::size_t sender) noexcept override {
      seen.emplace_back(f.frame.id, sender);
    }
  } rec;
  SimClock clock;
  MemoryBus bus(clock);
  bus.set_observer(&rec);
  auto* a = bus.attach();
  auto* b = bus.attach();
  a->send(frame(0x1, 0));
  b->send(frame(0x2, 0));
  ASSERT_EQ(rec.seen.size(), 2u);
  EXPECT_EQ(rec.seen[0], std::make_pair(std::uint32_t{0x1}, std::size_t{0}));
  EXPECT_EQ(rec.seen[1], std::make_pair(std::uint32_t{0x2}, std::size_t{1}));
}

TEST(MemoryBus, AttachLimit) {
  SimClock clock;
  MemoryBus bus(clock);
  for (std::size_t i = 0; i < MemoryBus::kMaxPorts; ++i) EXPECT_NE(bus.attach(), nullptr);
  EXPECT_EQ(bus.attach(), nullptr);
}

}  // namespace
}  // namespace windhover::hal
