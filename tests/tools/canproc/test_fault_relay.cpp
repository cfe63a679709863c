// windhover-faultproxy's relay (tools/lib/faults/relay.*) between two in-memory buses: the
// flight controller's and the plant's, with scripted peers, a simulated clock and no process.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "firmware/can/dronecan.hpp"
#include "firmware/can/sensor_frames.hpp"
#include "hal/mem/memory_bus.hpp"
#include "hal/mem/sim_clock.hpp"
#include "sitl/fault_injector.hpp"
#include "sitl/fault_spec.hpp"
#include "tools/lib/canproc/tick_done.hpp"
#include "tools/lib/faults/relay.hpp"

namespace windhover::tools {
namespace {

using sitl::LinkDirection;

std::vector<sitl::FaultSpec> specs(const std::vector<std::string>& texts) {
  std::vector<sitl::FaultSpec> out;
  for (const std::string& t : texts) {
    std::string error;
    const auto s = sitl::parse_fault_spec(t, error);
    EXPECT_TRUE(s.has_value()) << error;
    if (s) out.push_back(*s);
  }
  return out;
}

bool same(const hal::CanFrame& a, const hal::CanFrame& b) {
  if (a.id != b.id || a.len != b.len || a.extended != b.extended || a.remote != b.remote) return false;
  for (std::size_t i = 0; i < a.len; ++i) {
    if (a.data[i] != b.data[i]) return false;
  }
  return true;
}

// Two buses, the relay's port on each, and a peer port on each: the fc's and the plant's.
struct Rig {
  explicit Rig(const std::vector<std::string>& faults, std::uint64_t seed = 1,
               RelayMode mode = RelayMode::kLockstep)
      : injector(specs(faults), seed), relay(*fc_relay, *plant_relay, injector, mode, clock) {}

  /// The plant's frames of tick k: the snapshot 0x100..0x107 then the truth pair.
  std::vector<hal::CanFrame> plant_tick(std::uint32_t k) {
    can::SensorSample s;
    s.pos_m = {0.01 * k, -0.02 * k, 20.0 + 0.001 * k};
    s.vel_mps = {0.1, 0.2, 0.3 + 0.01 * k};
    s.tick = k;
    std::array<hal::CanFrame, can::kSensorFrameCount> sens{};
    can::encode_sensor_frames(s, counter, sens);
    can::TruthSample t;
    t.mass_kg = 1.0 + 0.001 * k;
    std::array<hal::CanFrame, can::kTruthFrameCount> truth{};
    can::encode_truth_frames(t, counter, truth);
    counter = counter.next();
    std::vector<hal::CanFrame> v(sens.begin(), sens.end());
    v.insert(v.end(), truth.begin(), truth.end());
    return v;
  }
  hal::CanFrame fc_command(std::uint32_t k) {
    const std::int16_t cmd[4] = {static_cast<std::int16_t>(k), 100, 200, 300};
    hal::CanFrame f;
    EXPECT_EQ(can::dronecan::encode_raw_command(cmd, 8, 10, static_cast<std::uint8_t>(k % 32), f),
              can::dronecan::Status::kOk);
    return f;
  }
  /// One lockstep exchange: the plant publishes tick k, the relay passes it, the fc answers.
  void exchange(std::uint32_t k) {
    for (const auto& f : plant_tick(k)) {
      plant_peer->send(f);
      sent_by_plant.push_back(f);
    }
    relay.pump();
    drain(*fc_peer, at_fc);
    const hal::CanFrame c = fc_command(k);
    fc_peer->send(c);
    sent_by_fc.push_back(c);
    relay.pump();
    drain(*plant_peer, at_plant);
  }
  /// Frames read by a peer; the plant's SIM_TICK_DONE frames are counted apart.
  void drain(hal::CanPort& p, std::vector<hal::CanFrame>& into) {
    hal::ReceivedFrame rf;
    while (p.receive(rf)) {
      if (is_tick_done(rf.frame)) {
        ++tick_done_at_plant;
      } else {
        into.push_back(rf.frame);
      }
    }
  }

  hal::SimClock clock;
  hal::MemoryBus fc_bus{clock};
  hal::MemoryBus plant_bus{clock};
  hal::MemoryBus::Port* fc_relay = fc_bus.attach();
  hal::MemoryBus::Port* fc_peer = fc_bus.attach();
  hal::MemoryBus::Port* plant_relay = plant_bus.attach();
  hal::MemoryBus::Port* plant_peer = plant_bus.attach();
  sitl::FaultInjector injector;
  FaultRelay relay;
  can::AliveCounter counter{};
  std::vector<hal::CanFrame> sent_by_plant, sent_by_fc, at_fc, at_plant;
  std::uint64_t tick_done_at_plant = 0;
};

// Frames relayed + frames still held = frames offered - dropped + duplicated + those passed
// around the faults (lockstep: the truth pair), per direction.
void expect_counters_add_up(const Rig& r, LinkDirection dir) {
  const RelayDirectionStats& st = r.relay.stats(dir);
  EXPECT_EQ(st.faults.frames + st.unfaulted, st.received);
  EXPECT_EQ(st.relayed + r.relay.pending(dir), st.received - st.faults.dropped + st.faults.duplicated);
  EXPECT_EQ(st.send_failures, 0u);
}

std::uint32_t sample_tick(const hal::CanFrame& f) {
  return static_cast<std::uint32_t>(f.data[5]) | (static_cast<std::uint32_t>(f.data[6]) << 8) |
         (static_cast<std::uint32_t>(f.data[7]) << 16);
}

TEST(FaultRelay, WithoutFaultsEveryFrameCrossesUnchangedAndInOrder) {
  Rig r({});
  for (std::uint32_t k = 0; k < 30; ++k) r.exchange(k);
  ASSERT_EQ(r.at_fc.size(), r.sent_by_plant.size());
  for (std::size_t i = 0; i < r.at_fc.size(); ++i) EXPECT_TRUE(same(r.at_fc[i], r.sent_by_plant[i])) << i;
  ASSERT_EQ(r.at_plant.size(), r.sent_by_fc.size());
  for (std::size_t i = 0; i < r.at_plant.size(); ++i) EXPECT_TRUE(same(r.at_plant[i], r.sent_by_fc[i])) << i;
  const auto& to_fc = r.relay.stats(LinkDirection::kToFlightController);
  const auto& to_plant = r.relay.stats(LinkDirection::kToPlant);
  EXPECT_EQ(to_fc.received, 300u);
  EXPECT_EQ(to_fc.relayed, 300u);
  EXPECT_EQ(to_fc.unfaulted, 60u);  // lockstep: the truth pairs go around the faults
  EXPECT_EQ(to_plant.received, 30u);
  EXPECT_EQ(to_plant.relayed, 30u);
  EXPECT_EQ(to_plant.tick_done, 30u);  // one per answer, beside the answer
  EXPECT_EQ(r.tick_done_at_plant, 30u);
  expect_counters_add_up(r, LinkDirection::kToFlightController);
  expect_counters_add_up(r, LinkDirection::kToPlant);
  EXPECT_EQ(r.relay.flight_time_us(), 29u * 10'000u);  // the plant's last tick
}

TEST(FaultRelay, DropOneRelaysNothingInEitherDirection) {
  Rig r({"drop:1"}, 1, RelayMode::kRealtime);
  for (std::uint32_t k = 0; k < 20; ++k) r.exchange(k);
  EXPECT_TRUE(r.at_fc.empty());
  EXPECT_TRUE(r.at_plant.empty());
  EXPECT_EQ(r.tick_done_at_plant, 0u);  // realtime: no handshake to keep
  for (const LinkDirection d : {LinkDirection::kToFlightController, LinkDirection::kToPlant}) {
    const auto& st = r.relay.stats(d);
    EXPECT_GT(st.received, 0u);
    EXPECT_EQ(st.relayed, 0u);
    EXPECT_EQ(st.faults.dropped, st.received);
    expect_counters_add_up(r, d);
  }
  EXPECT_EQ(r.injector.counters().dropped, 220u);  // 20 ticks of 10 frames + 20 commands
}

TEST(FaultRelay, DropOneInLockstepKeepsOnlyTheHandshake) {
  // No sensor frame and no command crosses; the truth pairs still end the fc's ticks and the
  // plant still learns that each tick was answered.
  Rig r({"drop:1"});
  for (std::uint32_t k = 0; k < 20; ++k) r.exchange(k);
  EXPECT_EQ(r.at_fc.size(), 40u);
  for (const auto& f : r.at_fc) EXPECT_TRUE(f.id == 0x1F0 || f.id == 0x1F1) << f.id;
  EXPECT_TRUE(r.at_plant.empty());
  EXPECT_EQ(r.tick_done_at_plant, 20u);
  EXPECT_EQ(r.injector.counters().dropped, 180u);  // 20 snapshots of 8 frames + 20 commands
  expect_counters_add_up(r, LinkDirection::kToFlightController);
  expect_counters_add_up(r, LinkDirection::kToPlant);
}

TEST(FaultRelay, MixedFaultsCountersAddUpPerDirectionAndToTheInjectorsTotal) {
  Rig r({"drop:0.1", "duplicate:0.2", "reorder:0.2", "bitflip:0.1", "delay:15@0.5-1"}, 3);
  for (std::uint32_t k = 0; k < 150; ++k) r.exchange(k);
  const auto& a = r.relay.stats(LinkDirection::kToFlightController);
  const auto& b = r.relay.stats(LinkDirection::kToPlant);
  for (const LinkDirection d : {LinkDirection::kToFlightController, LinkDirection::kToPlant}) {
    expect_counters_add_up(r, d);
    const auto& st = r.relay.stats(d);
    EXPECT_GT(st.faults.dropped, 0u);
    EXPECT_GT(st.faults.duplicated, 0u);
    EXPECT_GT(st.faults.reordered, 0u);
    EXPECT_GT(st.faults.bitflips, 0u);
    EXPECT_GT(st.faults.delayed, 0u);
  }
  const sitl::FaultCounters& all = r.injector.counters();
  EXPECT_EQ(a.faults.frames + b.faults.frames, all.frames);
  EXPECT_EQ(a.faults.dropped + b.faults.dropped, all.dropped);
  EXPECT_EQ(a.faults.duplicated + b.faults.duplicated, all.duplicated);
  EXPECT_EQ(a.faults.reordered + b.faults.reordered, all.reordered);
  EXPECT_EQ(a.faults.bitflips + b.faults.bitflips, all.bitflips);
  EXPECT_EQ(a.faults.delayed + b.faults.delayed, all.delayed);
  EXPECT_EQ(a.relayed, r.at_fc.size());
  EXPECT_EQ(b.relayed, r.at_plant.size());
  EXPECT_EQ(b.tick_done, 150u);
  // The delay window covers ticks 50..99 only: 8 sensor frames and a command each (the truth
  // pairs go around the faults), less those dropped first.
  EXPECT_LE(all.delayed, 450u);
  EXPECT_GE(all.delayed + all.dropped, 450u);
}

TEST(FaultRelay, TheSameSeedGivesTheSameFramesAndAnotherSeedOthers) {
  const std::vector<std::string> faults = {"drop:0.2", "duplicate:0.2", "reorder:0.3", "bitflip:0.2"};
  auto fly = [&](std::uint64_t seed) {
    Rig r(faults, seed);
    for (std::uint32_t k = 0; k < 100; ++k) r.exchange(k);
    return std::pair{r.at_fc, r.at_plant};
  };
  const auto a = fly(11);
  const auto b = fly(11);
  const auto c = fly(12);
  auto equal = [](const std::vector<hal::CanFrame>& x, const std::vector<hal::CanFrame>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!same(x[i], y[i])) return false;
    }
    return true;
  };
  ASSERT_FALSE(a.first.empty());
  EXPECT_TRUE(equal(a.first, b.first));
  EXPECT_TRUE(equal(a.second, b.second));
  EXPECT_FALSE(equal(a.first, c.first) && equal(a.second, c.second));
}

TEST(FaultRelay, LockstepWindowsFollowThePlantsTickNotTheClock) {
  // Ticks 5..9 (0.05 s <= t < 0.10 s) lost both ways; the clock never moves.
  Rig r({"burst@0.05-0.1"});
  for (std::uint32_t k = 0; k < 20; ++k) r.exchange(k);
  std::vector<std::uint32_t> ticks;
  for (const auto& f : r.at_fc) {
    if (f.id == 0x107) ticks.push_back(sample_tick(f));
  }
  std::vector<std::uint32_t> want;
  for (std::uint32_t k = 0; k < 20; ++k) {
    if (k < 5 || k >= 10) want.push_back(k);
  }
  EXPECT_EQ(ticks, want);
  // Whole ticks only: no sensor frame of 5..9 got through, only their truth pairs; nor a
  // command answering them, but the plant learnt of every answer.
  EXPECT_EQ(r.at_fc.size(), 15u * 10u + 5u * 2u);
  EXPECT_EQ(r.at_plant.size(), 15u);
  EXPECT_EQ(r.tick_done_at_plant, 20u);
  EXPECT_EQ(r.clock.now_us(), 0u);
}

TEST(FaultRelay, LockstepDelayIsRoundedUpToWholePlantTicks) {
  // delay:15 = 1.5 ticks: the frames of tick k go out with the plant's tick k+2, both ways,
  // while the truth pairs and the plant's SIM_TICK_DONE keep every tick's handshake.
  Rig r({"delay:15"});
  for (std::uint32_t j = 0; j < 10; ++j) {
    r.exchange(j);
    std::vector<std::uint32_t> snapshots;
    for (const auto& f : r.at_fc) {
      if (f.id == 0x107) snapshots.push_back(sample_tick(f));
    }
    const std::size_t want = j >= 2 ? j - 1 : 0;  // ticks 0..j-2
    ASSERT_EQ(snapshots.size(), want) << "after tick " << j;
    if (want > 0) {
      EXPECT_EQ(snapshots.back(), j - 2);
    }
    EXPECT_EQ(r.at_plant.size(), want) << "commands after tick " << j;
    EXPECT_EQ(r.tick_done_at_plant, j + 1);
  }
  EXPECT_EQ(r.relay.pending(LinkDirection::kToFlightController), 16u);  // ticks 8 and 9
  EXPECT_EQ(r.relay.pending(LinkDirection::kToPlant), 2u);
  expect_counters_add_up(r, LinkDirection::kToFlightController);
  expect_counters_add_up(r, LinkDirection::kToPlant);
}

TEST(FaultRelay, FreezeActsOnTheSensorFramesTowardsTheFcOnly) {
  Rig r({"freeze@0.1-1"});
  for (std::uint32_t k = 0; k < 30; ++k) r.exchange(k);
  const auto& to_fc = r.relay.stats(LinkDirection::kToFlightController);
  const auto& to_plant = r.relay.stats(LinkDirection::kToPlant);
  // Ticks 10..29: the first frame of each ID in the window is the frozen value itself.
  EXPECT_EQ(to_fc.faults.frozen, 19u * 8u);
  EXPECT_EQ(to_plant.faults.frozen, 0u);
  EXPECT_EQ(to_fc.relayed, 300u);
  EXPECT_EQ(to_plant.relayed, 30u);
  // Frozen values, counters and sample tick still advancing: 0x100 of tick 29 = tick 10's values.
  can::SensorReceiver rx;
  for (std::size_t i = 290; i < 300; ++i) rx.on_frame(hal::ReceivedFrame{r.at_fc[i], 0});
  can::SensorSample s;
  ASSERT_TRUE(rx.take(s));
  EXPECT_EQ(s.tick, 29u);
  EXPECT_NEAR(s.pos_m[0], 0.10, 1e-6);
}

TEST(FaultRelay, RealtimeDelayIsOnTheClockFromThePlantsFirstFrame) {
  Rig r({"delay:20"}, 1, RelayMode::kRealtime);
  r.clock.set_us(5'000'000);
  for (const auto& f : r.plant_tick(0)) r.plant_peer->send(f);
  r.relay.pump();
  r.drain(*r.fc_peer, r.at_fc);
  EXPECT_TRUE(r.at_fc.empty());
  EXPECT_EQ(r.relay.pending(LinkDirection::kToFlightController), 10u);
  EXPECT_EQ(r.relay.next_due_us(), 5'020'000u);
  r.clock.set_us(5'019'999);
  r.relay.pump();
  r.drain(*r.fc_peer, r.at_fc);
  EXPECT_TRUE(r.at_fc.empty());
  r.clock.set_us(5'020'000);
  r.relay.pump();
  r.drain(*r.fc_peer, r.at_fc);
  EXPECT_EQ(r.at_fc.size(), 10u);
  EXPECT_EQ(r.relay.next_due_us(), FaultRelay::kNever);
  EXPECT_EQ(r.relay.flight_time_us(), 20'000u);
}

TEST(FaultRelay, RealtimeHeldFrameGoesOutOnItsOwnAfterOnePeriod) {
  Rig r({"reorder:1"}, 1, RelayMode::kRealtime);
  r.clock.set_us(1'000);
  r.plant_peer->send(r.plant_tick(0)[0]);
  r.relay.pump();
  EXPECT_EQ(r.relay.pending(LinkDirection::kToFlightController), 1u);
  EXPECT_EQ(r.relay.next_due_us(), 11'000u);  // held for at most one control period
  r.clock.set_us(10'999);
  r.relay.pump();
  r.drain(*r.fc_peer, r.at_fc);
  EXPECT_TRUE(r.at_fc.empty());
  r.clock.set_us(11'000);
  r.relay.pump();
  r.drain(*r.fc_peer, r.at_fc);
  EXPECT_EQ(r.at_fc.size(), 1u);
  EXPECT_EQ(r.relay.stats(LinkDirection::kToFlightController).faults.reordered, 1u);
  expect_counters_add_up(r, LinkDirection::kToFlightController);
}

// A world for run_relay: the simulated clock moves only while the relay waits, to the next
// scripted event or by the wait's timeout.
class ScriptEnv final : public RelayEnv {
 public:
  explicit ScriptEnv(hal::SimClock& clock) : clock_(clock) {}
  void at(std::uint64_t t_us, std::function<void()> f) { events_.push_back({t_us, std::move(f)}); }
  [[nodiscard]] std::uint64_t now_us() const noexcept override { return clock_.now_us(); }
  bool wait_readable(std::int64_t timeout_us) noexcept override {
    ++waits;
    const std::uint64_t now = clock_.now_us();
    if (!events_.empty() && (timeout_us < 0 || events_.front().t_us <= now + static_cast<std::uint64_t>(timeout_us))) {
      auto e = std::move(events_.front());
      events_.pop_front();
      clock_.set_us(std::max(now, e.t_us));
      e.f();
      return true;
    }
    if (timeout_us < 0) {
      ADD_FAILURE() << "the relay waits forever at t = " << now << " us";
      return false;
    }
    clock_.set_us(now + static_cast<std::uint64_t>(timeout_us));
    return true;
  }
  [[nodiscard]] bool stop_requested() const noexcept override { return stop; }
  bool stop = false;
  std::uint64_t waits = 0;

 private:
  struct Event {
    std::uint64_t t_us;
    std::function<void()> f;
  };
  hal::SimClock& clock_;
  std::deque<Event> events_;
};

TEST(FaultRelay, RunEndsAfterTheQuietTimeoutWithEveryFrameRelayed) {
  Rig r({}, 1, RelayMode::kRealtime);
  ScriptEnv env(r.clock);
  for (std::uint32_t k = 0; k < 10; ++k) {
    env.at(1'000'000 + k * 10'000ull, [&r, k] {
      for (const auto& f : r.plant_tick(k)) r.plant_peer->send(f);
    });
    env.at(1'001'000 + k * 10'000ull, [&r, k] { r.fc_peer->send(r.fc_command(k)); });
  }
  const RelayExit why = run_relay(r.relay, env, {.start_timeout_s = 0.0, .idle_exit_s = 0.5});
  EXPECT_EQ(why, RelayExit::kIdle);
  EXPECT_EQ(r.clock.now_us(), 1'091'000u + 500'000u);  // the last frame + the quiet timeout
  EXPECT_EQ(r.relay.stats(LinkDirection::kToFlightController).relayed, 100u);
  EXPECT_EQ(r.relay.stats(LinkDirection::kToPlant).relayed, 10u);
}

TEST(FaultRelay, RunWaitsForADelayedFrameOnTheClockAndEndsOnNoTrafficOrStop) {
  {
    Rig r({"delay:30"}, 1, RelayMode::kRealtime);
    ScriptEnv env(r.clock);
    env.at(100, [&r] { r.fc_peer->send(r.fc_command(0)); });  // the fc's side is not flight time's origin
    env.at(200, [&r] {
      for (const auto& f : r.plant_tick(0)) r.plant_peer->send(f);
    });
    EXPECT_EQ(run_relay(r.relay, env, {.start_timeout_s = 0.0, .idle_exit_s = 1.0}), RelayExit::kIdle);
    r.drain(*r.fc_peer, r.at_fc);
    r.drain(*r.plant_peer, r.at_plant);
    EXPECT_EQ(r.at_fc.size(), 10u);  // released at 30 ms after the plant's first frame
    EXPECT_EQ(r.at_plant.size(), 1u);  // before the plant started: flight time 0, due 30 ms
    EXPECT_EQ(r.relay.pending(LinkDirection::kToFlightController), 0u);
  }
  {
    Rig r({});
    ScriptEnv env(r.clock);
    EXPECT_EQ(run_relay(r.relay, env, {.start_timeout_s = 2.0, .idle_exit_s = 1.0}), RelayExit::kNoTraffic);
    EXPECT_EQ(r.clock.now_us(), 2'000'000u);
  }
  {
    Rig r({});
    ScriptEnv env(r.clock);
    env.at(300'000, [&env] { env.stop = true; });
    EXPECT_EQ(run_relay(r.relay, env, {.start_timeout_s = 0.0, .idle_exit_s = 1.0}), RelayExit::kSignal);
    EXPECT_EQ(r.clock.now_us(), 300'000u);
  }
}

}  // namespace
}  // namespace windhover::tools
