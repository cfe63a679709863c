// The SocketCAN backend on a real (virtual) CAN interface: filters, kernel timestamps, waits,
// error frames and bus-off, own-frame observation, kernel drop counts, open errors. Runs where
// vcan0 is up (tools/uml/run-in-uml.sh); without it every test here fails, never skips.
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <string>
#include <vector>

#include "firmware/can/dronecan.hpp"
#include "hal/socketcan/socketcan_port.hpp"
#include "tools/lib/canproc/bus_setup.hpp"
#include "vcan_test_util.hpp"

namespace windhover {
namespace {

using testing::iface;

namespace sc = hal::socketcan;

std::unique_ptr<sc::SocketCanPort> open_or_fail(sc::Options opt) {
  opt.iface = iface();
  sc::SocketCanPort::OpenResult r = sc::SocketCanPort::open(opt);
  EXPECT_NE(r.port, nullptr) << r.error;
  return std::move(r.port);
}

hal::CanFrame raw_command(std::array<std::int16_t, 4> cmd, std::uint8_t prio, std::uint8_t node,
                          std::uint8_t tid) {
  hal::CanFrame f;
  EXPECT_EQ(can::dronecan::encode_raw_command(cmd, prio, node, tid, f), can::dronecan::Status::kOk);
  return f;
}

hal::CanFrame std_frame(std::uint32_t id, std::uint8_t first_byte) {
  hal::CanFrame f;
  f.id = id;
  f.len = 8;
  f.data = {first_byte, 1, 2, 3, 4, 5, 6, 7};
  return f;
}

// Reads until a frame comes or timeout_us passes.
bool receive_within(sc::SocketCanPort& p, hal::ReceivedFrame& out, std::int64_t timeout_us) {
  const std::uint64_t until = sc::monotonic_now_us() + static_cast<std::uint64_t>(timeout_us);
  for (;;) {
    if (p.receive(out)) return true;
    const std::uint64_t now = sc::monotonic_now_us();
    if (now >= until) return false;
    p.wait_readable(static_cast<std::int64_t>(until - now));
  }
}

TEST(SocketCanPort, MissingInterfaceIsAClearError) {
  sc::Options opt;
  opt.iface = "whnope0";
  const sc::SocketCanPort::OpenResult r = sc::SocketCanPort::open(opt);
  EXPECT_EQ(r.port, nullptr);
  EXPECT_NE(r.error.find("'whnope0' does not exist"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("ip link add dev whnope0 type vcan"), std::string::npos) << r.error;
}

TEST(SocketCanPort, NonCanInterfaceIsRefused) {
  sc::Options opt;
  opt.iface = "lo";
  const sc::SocketCanPort::OpenResult r = sc::SocketCanPort::open(opt);
  EXPECT_EQ(r.port, nullptr);
  EXPECT_NE(r.error.find("not a CAN interface"), std::string::npos) << r.error;
}

TEST(SocketCanPort, OverlongInterfaceNameIsRefused) {
  sc::Options opt;
  opt.iface = "a_name_longer_than_ifnamsiz";
  const sc::SocketCanPort::OpenResult r = sc::SocketCanPort::open(opt);
  EXPECT_EQ(r.port, nullptr);
  EXPECT_NE(r.error.find("bad CAN interface name"), std::string::npos) << r.error;
}

TEST(SocketCanPort, InvalidFramesAreRefusedNotAltered) {
  auto tx = open_or_fail({});
  auto rx = open_or_fail({});
  ASSERT_TRUE(tx && rx);
  hal::CanFrame too_long = std_frame(0x123, 0);
  too_long.len = 9;
  hal::CanFrame wide_id = std_frame(0x800, 0);  // 12 bits in an 11-bit frame
  EXPECT_EQ(tx->send(too_long), hal::SendStatus::kBusError);
  EXPECT_EQ(tx->send(wide_id), hal::SendStatus::kBusError);
  EXPECT_EQ(tx->stats().send_errors, 2u);
  EXPECT_EQ(tx->stats().frames_sent, 0u);
  hal::ReceivedFrame rf;
  EXPECT_FALSE(receive_within(*rx, rf, 50'000));  // nothing reached the bus
}

TEST(SocketCanPort, FlightControllerFiltersPassOnlyItsFramesWithKernelTimestamps) {
  auto tx = open_or_fail({});
  sc::Options o;
  o.filters = tools::flight_controller_filters(10, false);
  auto fc = open_or_fail(o);
  ASSERT_TRUE(tx && fc);

  // extended: must not pass the fc's 11-bit filters
  const hal::CanFrame raw_cmd = raw_command({1000, 2000, 3000, 4000}, 8, 10, 0);
  hal::CanFrame remote = std_frame(0x100, 0);
  remote.remote = true;
  remote.len = 0;
  const std::uint64_t before = sc::monotonic_now_us();
  for (const hal::CanFrame& f : {std_frame(0x0FF, 1), std_frame(0x108, 2), raw_cmd, remote,
                                 std_frame(0x100, 3), std_frame(0x107, 4), std_frame(0x1F1, 5),
                                 std_frame(0x1F2, 6)}) {
    ASSERT_EQ(tx->send(f), hal::SendStatus::kOk);
  }
  std::vector<hal::ReceivedFrame> got;
  hal::ReceivedFrame rf;
  while (receive_within(*fc, rf, 100'000)) got.push_back(rf);
  const std::uint64_t after = sc::monotonic_now_us();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].frame, std_frame(0x100, 3));
  EXPECT_EQ(got[1].frame, std_frame(0x107, 4));
  EXPECT_EQ(got[2].frame, std_frame(0x1F1, 5));
  for (const auto& g : got) {
    // Kernel receive time, on the monotonic clock: between the first send and the last read.
    EXPECT_GE(g.timestamp_us, before);
    EXPECT_LE(g.timestamp_us, after);
  }
  EXPECT_LE(got[0].timestamp_us, got[1].timestamp_us);
  EXPECT_LE(got[1].timestamp_us, got[2].timestamp_us);
  const std::uint64_t rt = sc::realtime_now_us();
  EXPECT_LE(fc->last_realtime_us(), rt);
  EXPECT_GT(fc->last_realtime_us(), rt - 2'000'000u);
  EXPECT_EQ(fc->stats().frames_received, 3u);
  EXPECT_EQ(tx->stats().frames_sent, 8u);
}

TEST(SocketCanPort, PlantFiltersPassRawCommandAndNodeStatusFromAnyNode) {
  auto tx = open_or_fail({});
  sc::Options o;
  o.filters = tools::plant_filters(false);
  auto plant = open_or_fail(o);
  ASSERT_TRUE(tx && plant);
  const hal::CanFrame a = raw_command({1, 2, 3, 4}, 8, 10, 0);
  const hal::CanFrame b = raw_command({1, 2, 3, 4}, 3, 42, 7);
  hal::CanFrame c;
  ASSERT_EQ(can::dronecan::encode_node_status({}, 24, 10, 0, c), can::dronecan::Status::kOk);
  hal::CanFrame esc_status = a;  // another DroneCAN type (ESC Status, 1034) from node 10
  esc_status.id = can::dronecan::message_id(8, 1034, 10);
  for (const hal::CanFrame& f : {std_frame(0x100, 0), esc_status, a, b, c}) {
    ASSERT_EQ(tx->send(f), hal::SendStatus::kOk);
  }
  std::vector<hal::CanFrame> got;
  hal::ReceivedFrame rf;
  while (receive_within(*plant, rf, 100'000)) got.push_back(rf.frame);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0], a);
  EXPECT_EQ(got[1], b);
  EXPECT_EQ(got[2], c);
}

TEST(SocketCanPort, WaitTimesOutWhenNothingArrives) {
  sc::Options o;
  o.filters = {{0x7AB, 0x7FF, false}};  // an ID nobody sends
  auto p = open_or_fail(o);
  ASSERT_TRUE(p);
  const std::uint64_t t0 = sc::monotonic_now_us();
  EXPECT_EQ(p->wait_readable(30'000), sc::WaitResult::kTimeout);
  const std::uint64_t waited = sc::monotonic_now_us() - t0;
  EXPECT_GE(waited, 30'000u);
  EXPECT_LT(waited, 1'000'000u);
  hal::ReceivedFrame rf;
  EXPECT_FALSE(p->receive(rf));  // non-blocking: returns at once
  EXPECT_EQ(p->wait_readable(0), sc::WaitResult::kTimeout);
}

TEST(SocketCanPort, BusOffIsReportedAndBlocksSendingUntilRestart) {
  auto injector = open_or_fail({});
  sc::Options o;
  o.filters = {{0x321, 0x7FF, false}};
  auto p = open_or_fail(o);
  sc::Options deaf;
  deaf.error_mask = 0;
  auto no_errors = open_or_fail(deaf);
  ASSERT_TRUE(injector && p && no_errors);

  // vcan never raises error frames itself, but any node may write one: a bus-off frame.
  hal::CanFrame bus_off;
  bus_off.error = true;
  bus_off.id = sc::kErrBusOff;
  bus_off.len = 8;
  ASSERT_EQ(injector->send(bus_off), hal::SendStatus::kOk);
  hal::ReceivedFrame rf;
  ASSERT_TRUE(receive_within(*p, rf, 200'000));
  EXPECT_TRUE(rf.frame.error);
  EXPECT_EQ(rf.frame.id, sc::kErrBusOff);
  EXPECT_TRUE(p->stats().bus_off);
  EXPECT_EQ(p->stats().bus_off_events, 1u);
  EXPECT_EQ(p->stats().error_frames, 1u);
  EXPECT_EQ(p->send(std_frame(0x321, 0)), hal::SendStatus::kBusError);
  EXPECT_EQ(p->stats().send_refused_bus_off, 1u);

  hal::CanFrame restarted = bus_off;
  restarted.id = sc::kErrRestarted;
  hal::CanFrame ctrl = bus_off;
  ctrl.id = sc::kErrController;
  ASSERT_EQ(injector->send(ctrl), hal::SendStatus::kOk);
  ASSERT_EQ(injector->send(restarted), hal::SendStatus::kOk);
  ASSERT_TRUE(receive_within(*p, rf, 200'000));
  ASSERT_TRUE(receive_within(*p, rf, 200'000));
  EXPECT_FALSE(p->stats().bus_off);
  EXPECT_EQ(p->stats().restarts, 1u);
  EXPECT_EQ(p->stats().controller_problems, 1u);
  EXPECT_EQ(p->stats().error_frames, 3u);
  EXPECT_EQ(p->send(std_frame(0x321, 0)), hal::SendStatus::kOk);

  // A port that asked for no error frames sees none (only the data frame above).
  std::size_t seen = 0;
  while (receive_within(*no_errors, rf, 100'000)) {
    EXPECT_FALSE(rf.frame.error);
    ++seen;
  }
  EXPECT_EQ(seen, 1u);
  EXPECT_EQ(no_errors->stats().error_frames, 0u);
}

class Recorder final : public hal::BusObserver {
 public:
  std::vector<std::pair<hal::ReceivedFrame, std::size_t>> frames;
  void on_frame(const hal::ReceivedFrame& f, std::size_t sender) noexcept override {
    frames.emplace_back(f, sender);
  }
};

TEST(SocketCanPort, OwnFramesReachTheObserverOnlyWithTheTimestampOthersSee) {
  sc::Options o;
  o.filters = {{0x222, 0x7FF, false}, {0x223, 0x7FF, false}};
  o.observe_own_frames = true;
  auto p = open_or_fail(o);
  sc::Options l;
  l.filters = {{0x222, 0x7FF, false}};
  auto listener = open_or_fail(l);
  auto other = open_or_fail({});
  ASSERT_TRUE(p && listener && other);
  Recorder rec;
  p->set_observer(&rec);

  ASSERT_EQ(p->send(std_frame(0x222, 9)), hal::SendStatus::kOk);
  ASSERT_EQ(other->send(std_frame(0x223, 8)), hal::SendStatus::kOk);
  hal::ReceivedFrame rf;
  ASSERT_TRUE(receive_within(*p, rf, 200'000));  // skips its own frame, returns the other's
  EXPECT_EQ(rf.frame, std_frame(0x223, 8));
  EXPECT_FALSE(p->receive(rf));
  ASSERT_EQ(rec.frames.size(), 2u);
  EXPECT_EQ(rec.frames[0].first.frame, std_frame(0x222, 9));
  EXPECT_EQ(rec.frames[0].second, sc::kOwnFrame);
  EXPECT_EQ(rec.frames[1].second, sc::kOtherNode);
  EXPECT_EQ(p->stats().own_frames_seen, 1u);
  EXPECT_EQ(p->stats().frames_received, 1u);

  // The kernel stamps a frame once; every socket, the sender's echo included, sees that stamp.
  ASSERT_TRUE(receive_within(*listener, rf, 200'000));
  EXPECT_EQ(listener->last_realtime_us(), rec.frames[0].first.timestamp_us);
}

TEST(SocketCanPort, KernelDropsAreCounted) {
  sc::Options o;
  o.filters = {{0x444, 0x7FF, false}};
  o.receive_buffer_bytes = 1;  // the kernel rounds up to its minimum: a few frames
  auto slow = open_or_fail(o);
  auto tx = open_or_fail({});
  ASSERT_TRUE(slow && tx);
  constexpr std::uint64_t kSent = 500;
  for (std::uint64_t i = 0; i < kSent; ++i) {
    hal::SendStatus st;
    while ((st = tx->send(std_frame(0x444, static_cast<std::uint8_t>(i)))) == hal::SendStatus::kQueueFull) {
      tx->wait_writable(10'000);
    }
    ASSERT_EQ(st, hal::SendStatus::kOk);
  }
  std::uint64_t got = 0;
  hal::ReceivedFrame rf;
  while (receive_within(*slow, rf, 100'000)) ++got;
  EXPECT_LT(got, kSent);
  // SO_RXQ_OVFL rides on the next frame read: one more, now that there is room, carries the
  // drops of the flood's tail. Then nothing is lost unaccounted.
  ASSERT_EQ(tx->send(std_frame(0x444, 0xEE)), hal::SendStatus::kOk);
  ASSERT_TRUE(receive_within(*slow, rf, 200'000));
  ++got;
  EXPECT_EQ(rf.frame, std_frame(0x444, 0xEE));
  EXPECT_GT(slow->stats().kernel_drops, 0u);
  EXPECT_EQ(got + slow->stats().kernel_drops, kSent + 1);
}

}  // namespace
}  // namespace windhover
