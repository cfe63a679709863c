// FcDriver on the in-memory bus with a simulated clock: lockstep order and the in-process
// commands, the truth grace, a missing plant, the real-time loop and bus-off. The plant is a
// scripted peer around the real PlantNode.
#include "tools/lib/canproc/fc_driver.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "firmware/can/dronecan.hpp"
#include "firmware/control/period.hpp"
#include "tests/tools/canproc/sim_env.hpp"
#include "tools/lib/canproc/tick_done.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"
#include "tools/lib/runner/plant_rig.hpp"

namespace windhover::tools {
namespace {

using testing::kNever;
namespace dc = can::dronecan;

bool is_command(const hal::CanFrame& f) {
  dc::RawCommand c;
  dc::TransferInfo i;
  return dc::decode_raw_command(f, c, i) == dc::Status::kOk;
}

// Every frame on the bus with its time, and the rotor commands alone.
struct Recorder final : hal::BusObserver {
  struct Entry {
    hal::ReceivedFrame rf;
    std::size_t sender;
  };
  std::vector<Entry> all;
  std::vector<hal::CanFrame> commands;
  void on_frame(const hal::ReceivedFrame& rf, std::size_t sender) noexcept override {
    all.push_back({rf, sender});
    if (is_command(rf.frame)) commands.push_back(rf.frame);
  }
};

// The plant as the fc sees it: publishes tick 0 at t = 0, and each later tick `latency_us`
// after the command of the previous one, or `command_timeout_us` after its publish when no
// command came. realtime: publishes every Ts whatever the fc does. Injects a bus-off error
// frame before tick `bus_off_tick` and the restart before `restart_tick`.
class PlantPeer final : public testing::Peer {
 public:
  PlantPeer(const Scenario& sc, hal::MemoryBus::Port& port, bool truth)
      : sc_(sc), port_(port), rig_(sc), node_(rig_.plant(), port, truth), last_(last_tick(sc)) {}
  std::uint64_t latency_us = 1000;
  std::uint64_t command_timeout_us = 5000;
  bool realtime = false;
  std::uint64_t bus_off_tick = kNever, restart_tick = kNever;
  std::uint64_t ticks_published = 0;

  std::uint64_t poll(std::uint64_t now) override {
    if (!started_) {
      started_ = true;
      publish(now);
    }
    if (done_) return kNever;
    if (realtime) {
      if (now >= next_publish_) {
        node_.receive();
        node_.advance(now);
        if (k_ == last_) return done(), kNever;
        ++k_;
        publish(now);
      }
      return next_publish_;
    }
    if (awaiting_) {
      const std::uint64_t before = node_.counters().commands;
      node_.receive();
      if (node_.counters().commands != before || now >= deadline_) {
        awaiting_ = false;
        if (k_ == last_) return done(), kNever;
        next_publish_ = node_.counters().commands != before ? now + latency_us : now;
      }
    }
    if (!awaiting_ && now >= next_publish_) {
      node_.advance(now);
      ++k_;
      publish(now);
    }
    return awaiting_ ? deadline_ : next_publish_;
  }

 private:
  void done() { done_ = true; }
  void publish(std::uint64_t now) {
    if (k_ == bus_off_tick) send_error(0x040u);
    if (k_ == restart_tick) send_error(0x100u);
    node_.publish();
    ++ticks_published;
    awaiting_ = !realtime;
    deadline_ = now + command_timeout_us;
    next_publish_ = realtime ? now + control::kTs_us : kNever;
  }
  void send_error(std::uint32_t cls) {
    hal::CanFrame f;
    f.error = true;
    f.id = cls;
    f.len = 8;
    port_.send(f);
  }

  Scenario sc_;
  hal::MemoryBus::Port& port_;
  PlantRig rig_;
  sitl::PlantNode node_;
  std::uint64_t last_;
  std::uint64_t k_ = 0;
  bool started_ = false, awaiting_ = false, done_ = false;
  std::uint64_t deadline_ = 0, next_publish_ = kNever;
};

// The fc's world: bus, clock, the plant peer on port 0 and the driver on port 1.
struct FcWorld {
  explicit FcWorld(const Scenario& sc, bool truth = true, std::uint64_t read_cost_us = 0)
      : bus(clock),
        plant_port(bus.attach()),
        fc_port(bus.attach()),
        plant(sc, *plant_port, truth),
        env(clock, *fc_port, &plant),
        port(*fc_port, env, read_cost_us),
        errors("windhover-fc", "mem0", diag = std::tmpfile()),
        driver(port, env, &errors),
        fc(std::make_unique<app::FlightTask>(flight_config(sc), driver.port())) {
    bus.set_observer(&rec);
  }
  ~FcWorld() { std::fclose(diag); }
  std::string diagnostics() const {
    std::rewind(diag);
    std::string s;
    for (int c; (c = std::fgetc(diag)) != EOF;) s.push_back(static_cast<char>(c));
    return s;
  }

  hal::SimClock clock;
  hal::MemoryBus bus;
  hal::MemoryBus::Port* plant_port;
  hal::MemoryBus::Port* fc_port;
  PlantPeer plant;
  testing::SimEnv env;
  testing::DriverPort port;
  std::FILE* diag = nullptr;
  BusErrorReporter errors;
  FcDriver driver;
  std::unique_ptr<app::FlightTask> fc;
  Recorder rec;
};

Scenario short_flight() {
  Scenario sc;
  sc.duration_s = 0.5;  // ticks 0..50; the payload step at 4 s is not reached
  return sc;
}

TEST(FcDriverLockstep, StepsOncePerTickInBusOrderWithTheInProcessCommands) {
  const Scenario sc = short_flight();
  FcWorld w(sc);
  FcDriverSettings s;
  s.start_timeout_s = 1.0;
  s.idle_exit_s = 0.5;
  FcLockstepResult res;
  EXPECT_EQ(w.driver.run_lockstep(s, *w.fc, res), FcExit::kIdle);
  EXPECT_EQ(res.steps, last_tick(sc) + 1);  // the last snapshot is answered too
  EXPECT_EQ(res.truth_grace_expired, 0u);
  EXPECT_EQ(w.fc->counters().missed_snapshots, 0u);

  // Order: each tick's 8 sensor and 2 truth frames, then (and only then) its command, before
  // the next tick's first frame.
  std::size_t plant_frames_since_command = 0;
  std::size_t commands = 0;
  for (const auto& e : w.rec.all) {
    if (e.sender == 0) {
      ++plant_frames_since_command;
      continue;
    }
    if (!is_command(e.rf.frame)) continue;  // NodeStatus
    EXPECT_EQ(plant_frames_since_command, 10u) << "command " << commands;
    plant_frames_since_command = 0;
    ++commands;
  }
  EXPECT_EQ(commands, res.steps);

  // The same commands as the in-process run (which does not answer the last sample).
  Recorder in_process;
  run_scenario(sc, nullptr, &in_process);
  ASSERT_EQ(in_process.commands.size(), last_tick(sc));
  for (std::size_t i = 0; i < in_process.commands.size(); ++i) {
    EXPECT_EQ(w.rec.commands[i], in_process.commands[i]) << "tick " << i;
  }
  // Idle exit: half a second of simulated silence after its last command.
  EXPECT_EQ(w.clock.now_us() - w.rec.all.back().rf.timestamp_us, 500'000u);
}

TEST(FcDriverLockstep, StepsAfterTheTruthGraceWhenThePlantSendsNoTruth) {
  const Scenario sc = short_flight();
  FcWorld w(sc, /*truth=*/false);
  w.plant.command_timeout_us = 100'000;
  FcDriverSettings s;
  s.start_timeout_s = 1.0;
  s.idle_exit_s = 0.5;
  s.truth_grace_ms = 20.0;
  FcLockstepResult res;
  EXPECT_EQ(w.driver.run_lockstep(s, *w.fc, res), FcExit::kIdle);
  EXPECT_EQ(res.steps, last_tick(sc) + 1);
  EXPECT_EQ(res.truth_grace_expired, res.steps);
  // Each command leaves exactly the grace after the snapshot that closed.
  std::uint64_t snapshot_done_us = 0;
  for (const auto& e : w.rec.all) {
    if (e.sender == 0) snapshot_done_us = e.rf.timestamp_us;
    if (e.sender == 1 && is_command(e.rf.frame)) {
      EXPECT_EQ(e.rf.timestamp_us - snapshot_done_us, 20'000u);
    }
  }
}

// Real sensors (issue 22): no snapshot; the truth pair closes each tick, every step is answered
// with SIM_TICK_DONE (after its command, if any), and the commands are the in-process flight's,
// bit for bit, on both profiles, through the EKF's start at tick 1 and the 120 ms GNSS latency.
TEST(FcDriverLockstep, OnRealSensorsTheTruthPairClosesTheTickAndTheCommandsAreTheInProcessOnes) {
  for (const sitl::SensorProfile p : {sitl::SensorProfile::kMocap, sitl::SensorProfile::kGnss}) {
    SCOPED_TRACE(std::string(sitl::name(p)));
    Scenario sc = short_flight();
    sc.duration_s = 6.0;  // past the transfer IDs' wrap (32 RawIMU) and a dozen GNSS fixes
    sc.sensors = sitl::sensor_profile_params(p);
    FcWorld w(sc);
    FcDriverSettings s;
    s.start_timeout_s = 1.0;
    s.idle_exit_s = 0.5;
    s.real_sensors = true;
    FcLockstepResult res;
    EXPECT_EQ(w.driver.run_lockstep(s, *w.fc, res), FcExit::kIdle);
    EXPECT_EQ(res.steps, last_tick(sc) + 1);
    EXPECT_EQ(res.tick_done_failures, 0u);
    EXPECT_EQ(w.fc->nav().counters().unhealthy_ticks, 0u);
    // Each step's answer: at most one command, then one SIM_TICK_DONE, before the next tick.
    std::size_t done = 0, commands = 0, since_done = 0;
    for (const auto& e : w.rec.all) {
      if (e.sender != 1) continue;
      if (is_command(e.rf.frame)) {
        ++commands;
        ++since_done;
        EXPECT_LE(since_done, 1u) << "step " << done;
      }
      if (is_tick_done(e.rf.frame)) {
        ++done;
        since_done = 0;
      }
    }
    EXPECT_EQ(done, res.steps);
    EXPECT_EQ(commands, res.steps - 1);  // tick 0 has no IMU interval: no command
    Recorder in_process;
    run_scenario(sc, nullptr, &in_process);
    ASSERT_EQ(in_process.commands.size(), last_tick(sc) - 1);  // ticks 1 .. last - 1
    ASSERT_GE(w.rec.commands.size(), in_process.commands.size());
    for (std::size_t i = 0; i < in_process.commands.size(); ++i) {
      EXPECT_EQ(w.rec.commands[i], in_process.commands[i]) << "command " << i;
    }
  }
}

TEST(FcDriverLockstep, GivesUpWhenNoPlantAnswersWithinTheStartTimeout) {
  hal::SimClock clock;
  hal::MemoryBus bus(clock);
  hal::MemoryBus::Port* fc_port = bus.attach();
  testing::SimEnv env(clock, *fc_port, nullptr);
  FcDriver driver(*fc_port, env, nullptr);
  const auto fc = std::make_unique<app::FlightTask>(flight_config(Scenario{}), driver.port());
  FcDriverSettings s;
  s.start_timeout_s = 2.5;
  FcLockstepResult res;
  EXPECT_EQ(driver.run_lockstep(s, *fc, res), FcExit::kNoPlant);
  EXPECT_EQ(res.steps, 0u);
  EXPECT_EQ(clock.now_us(), 2'500'000u);
  FcRealtimeResult rt(1000);
  EXPECT_EQ(driver.run_realtime(s, *fc, rt), FcExit::kNoPlant);
  EXPECT_EQ(rt.steps, 0u);
}

TEST(FcDriverRealtime, StepsOnItsOwnDeadlinesPhaseShiftedAfterTheFirstSnapshot) {
  const Scenario sc = short_flight();
  FcWorld w(sc);
  w.plant.realtime = true;
  FcDriverSettings s;
  s.start_timeout_s = 1.0;
  s.idle_exit_s = 0.1;
  s.phase_us = 2000;
  FcRealtimeResult res(1000);
  EXPECT_EQ(w.driver.run_realtime(s, *w.fc, res), FcExit::kIdle);
  // The plant published ticks 0..50 at k Ts; the fc commanded each at k Ts + phase, then
  // ran on until 0.1 s of silence.
  std::vector<std::uint64_t> command_times;
  for (const auto& e : w.rec.all) {
    if (e.sender == 1 && is_command(e.rf.frame)) command_times.push_back(e.rf.timestamp_us);
  }
  ASSERT_GE(command_times.size(), last_tick(sc) + 1);
  for (std::size_t k = 0; k < command_times.size(); ++k) {
    EXPECT_EQ(command_times[k], k * control::kTs_us + 2000) << "tick " << k;
  }
  EXPECT_EQ(w.fc->counters().missed_snapshots, res.steps - (last_tick(sc) + 1));
  EXPECT_EQ(res.lateness.late_ticks(), 0u);
  EXPECT_EQ(res.lateness.worst_us(), 0u);
  EXPECT_EQ(res.overruns, 0u);
}

TEST(FcDriverRealtime, CountsAStepThatEndsAfterTheNextDeadlineAsAnOverrun) {
  const Scenario sc = short_flight();
  // Reading the bus costs 11 ms per frame: every step ends after the next deadline.
  FcWorld w(sc, true, /*read_cost_us=*/11'000);
  w.plant.realtime = true;
  FcDriverSettings s;
  s.start_timeout_s = 1.0;
  s.idle_exit_s = 0.05;
  FcRealtimeResult res(1000);
  w.driver.run_realtime(s, *w.fc, res);
  EXPECT_GT(res.steps, 0u);
  EXPECT_EQ(res.overruns, res.steps);
  EXPECT_GT(res.lateness.late_ticks(), 0u);
}

TEST(FcDriverLockstep, SaysBusOffAndTheRestartAndFliesOnAfterIt) {
  const Scenario sc = short_flight();
  FcWorld w(sc);
  w.plant.bus_off_tick = 10;
  w.plant.restart_tick = 20;
  FcDriverSettings s;
  s.start_timeout_s = 1.0;
  s.idle_exit_s = 0.5;
  FcLockstepResult res;
  EXPECT_EQ(w.driver.run_lockstep(s, *w.fc, res), FcExit::kIdle);
  EXPECT_EQ(w.errors.bus_off_events(), 1u);
  EXPECT_EQ(w.errors.restarts(), 1u);
  EXPECT_EQ(w.errors.error_frames(), 2u);
  EXPECT_FALSE(w.errors.bus_off());
  const std::string said = w.diagnostics();
  EXPECT_NE(said.find("mem0 is bus-off"), std::string::npos) << said;
  EXPECT_NE(said.find("restarted after bus-off"), std::string::npos) << said;
  // Ticks 10..19 could not be commanded; the plant timed them out and the fc stepped on.
  EXPECT_EQ(res.steps, last_tick(sc) + 1);
  EXPECT_EQ(w.fc->counters().send_failures, w.port.refused());
  EXPECT_GE(w.port.refused(), 10u);
  EXPECT_EQ(w.rec.commands.size(), res.steps - 10);
}

}  // namespace
}  // namespace windhover::tools
