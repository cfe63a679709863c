// PlantDriver on the in-memory bus with a simulated clock: lockstep flies the in-process
// flight, a missing flight controller, a late command (within and beyond the step timeout),
// the real-time command window and bus-off. The flight controller is a scripted peer around
// the real FlightTask.
#include "tools/lib/canproc/plant_driver.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include "firmware/app/flight_task.hpp"
#include "firmware/control/period.hpp"
#include "tests/tools/canproc/sim_env.hpp"
#include "tools/lib/canproc/tick_done.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"
#include "tools/lib/runner/plant_rig.hpp"

namespace windhover::tools {
namespace {

using testing::kNever;

// The flight controller as the plant sees it: steps `delay_us(k)` after the k-th complete
// frame set (8 sensor + 2 truth frames) reached its port, and stops after stop_after_steps.
// on_poll runs whenever time moves (to inject frames at a given time).
// real_sensors (set it as a bus observer): the tick is the plant's truth pair, and each step is
// answered with SIM_TICK_DONE, as windhover-fc's FcDriver does on real sensors.
class FcPeer final : public testing::Peer, public hal::BusObserver {
 public:
  FcPeer(const Scenario& sc, hal::MemoryBus::Port& port)
      : port_(port), fc_(std::make_unique<app::FlightTask>(flight_config(sc), port)) {}
  std::function<std::uint64_t(std::uint64_t k)> delay_us = [](std::uint64_t) { return 500; };
  std::function<void(std::uint64_t now_us)> on_poll;
  std::uint64_t stop_after_steps = kNever;
  std::uint64_t steps = 0;
  bool real_sensors = false;

  void on_frame(const hal::ReceivedFrame& rf, std::size_t sender) noexcept override {
    if (sender == 0 && !rf.frame.extended && rf.frame.id == 0x1F1) ++truth_pairs_;
  }

  std::uint64_t poll(std::uint64_t now) override {
    if (on_poll) on_poll(now);
    if (steps >= stop_after_steps) return kNever;
    const bool set_in = real_sensors ? truth_pairs_ > sets_ : port_.pending() >= 10;
    if (next_step_ == kNever && set_in) next_step_ = now + delay_us(sets_++);
    if (now >= next_step_) {
      fc_->step();
      ++steps;
      next_step_ = kNever;
      if (real_sensors) (void)port_.send(tick_done_frame());
    }
    return next_step_;
  }

 private:
  hal::MemoryBus::Port& port_;
  std::unique_ptr<app::FlightTask> fc_;
  std::uint64_t sets_ = 0;
  std::uint64_t next_step_ = kNever;
  std::uint64_t truth_pairs_ = 0;
};

struct PlantWorld {
  explicit PlantWorld(const Scenario& sc_, bool lockstep = true, std::uint64_t read_cost_us = 0)
      : sc(sc_),
        bus(wall),
        plant_port(bus.attach()),
        fc_port(bus.attach()),
        fc(sc, *fc_port),
        env(wall, *plant_port, &fc),
        port(*plant_port, env, read_cost_us),
        diag(std::tmpfile()),
        errors("windhover-plant", "mem0", diag),
        driver(port, env, &errors, "windhover-plant", lockstep ? &flight_time : nullptr, diag),
        rig(sc),
        node(rig.plant(), driver.port(), /*publish_truth=*/true),
        flight(sc, rig.plant(), node) {}
  ~PlantWorld() { std::fclose(diag); }
  std::string diagnostics() const {
    std::rewind(diag);
    std::string s;
    for (int c; (c = std::fgetc(diag)) != EOF;) s.push_back(static_cast<char>(c));
    return s;
  }

  Scenario sc;
  hal::SimClock wall;         // the driver's clock (the monotonic clock of a real process)
  hal::SimClock flight_time;  // lockstep: simulated time, k Ts at tick k
  hal::MemoryBus bus;
  hal::MemoryBus::Port* plant_port;
  hal::MemoryBus::Port* fc_port;
  FcPeer fc;
  testing::SimEnv env;
  testing::DriverPort port;
  std::FILE* diag;
  BusErrorReporter errors;
  PlantDriver driver;
  PlantRig rig;
  sitl::PlantNode node;
  PlantFlight flight;
};

Scenario short_flight(double duration_s = 0.5) {
  Scenario sc;
  sc.duration_s = duration_s;
  return sc;
}

TEST(PlantDriverLockstep, FliesTheInProcessFlightToTheLastDigit) {
  const Scenario sc = short_flight(1.0);
  PlantWorld w(sc);
  // A slow answer (900 ms on tick 30) is still inside the 1 s step timeout: lockstep waits.
  w.fc.delay_us = [](std::uint64_t k) -> std::uint64_t { return k == 30 ? 900'000 : 700; };
  PlantDriverSettings s;
  PlantLockstepStats st;
  EXPECT_EQ(w.driver.run_lockstep(s, w.flight, w.flight_time, st), PlantOutcome::kFlown);
  EXPECT_EQ(st.command_timeouts, 0u);
  EXPECT_EQ(st.ticks_without_command, 0u);
  EXPECT_EQ(st.preflight_publishes, 1u);
  EXPECT_EQ(st.final_answers, 1u);
  EXPECT_EQ(w.flight.ticks, last_tick(sc) + 1);
  EXPECT_EQ(w.node.counters().commands, last_tick(sc));
  const Metrics m = w.flight.metrics.result();
  const RunResult ref = run_scenario(sc);
  EXPECT_EQ(m.mse_t, ref.metrics.mse_t);
  EXPECT_EQ(m.max_z, ref.metrics.max_z);
  EXPECT_EQ(m.samples, ref.metrics.samples);
  EXPECT_EQ(w.flight_time.now_us(), last_tick(sc) * control::kTs_us);
}

// The plant's position at the last sample of the in-process flight.
std::array<double, 3> run_scenario_final_position(const Scenario& sc) {
  struct Last final : RunObserver {
    std::array<double, 3> pos{};
    void on_tick(const TickRecord& r) override { pos = r.state.pos_m; }
  } last;
  run_scenario(sc, &last);
  return last.pos;
}

// Real sensors (issue 22): the plant publishes the sensor messages and the truth pair, waits for
// the fc's SIM_TICK_DONE (its first step commands nothing), and flies windhover-sim's flight to
// the last digit, on both profiles.
TEST(PlantDriverLockstep, OnRealSensorsFliesTheInProcessFlightToTheLastDigit) {
  for (const sitl::SensorProfile p : {sitl::SensorProfile::kMocap, sitl::SensorProfile::kGnss}) {
    SCOPED_TRACE(std::string(sitl::name(p)));
    Scenario sc = short_flight(6.0);  // past the transfer IDs' wrap and a dozen GNSS fixes
    sc.sensors = sitl::sensor_profile_params(p);
    PlantWorld w(sc);
    w.fc.real_sensors = true;
    w.bus.set_observer(&w.fc);
    PlantDriverSettings s;
    PlantLockstepStats st;
    EXPECT_EQ(w.driver.run_lockstep(s, w.flight, w.flight_time, st), PlantOutcome::kFlown);
    EXPECT_EQ(st.command_timeouts, 0u);
    EXPECT_EQ(st.preflight_publishes, 1u);
    EXPECT_EQ(st.final_answers, 1u);
    EXPECT_EQ(w.driver.watch().tick_done, last_tick(sc) + 1);
    EXPECT_EQ(w.node.counters().commands, last_tick(sc) - 1);  // none for tick 0
    EXPECT_GT(w.node.sensor_counters().imu, 0u);
    const Metrics m = w.flight.metrics.result();
    const RunResult ref = run_scenario(sc);
    EXPECT_EQ(m.mse_t, ref.metrics.mse_t);
    EXPECT_EQ(m.max_t, ref.metrics.max_t);
    EXPECT_EQ(m.max_z, ref.metrics.max_z);
    EXPECT_EQ(m.samples, ref.metrics.samples);
    EXPECT_EQ(w.rig.plant().state().pos_m, run_scenario_final_position(sc));
  }
}

TEST(PlantDriverLockstep, GivesUpWhenNoFlightControllerAnswersRepublishingTheFirstSnapshot) {
  const Scenario sc = short_flight();
  PlantWorld w(sc);
  w.fc.stop_after_steps = 0;  // never answers
  PlantDriverSettings s;
  s.start_timeout_s = 1.0;
  s.start_repeat_ms = 200.0;
  PlantLockstepStats st;
  EXPECT_EQ(w.driver.run_lockstep(s, w.flight, w.flight_time, st), PlantOutcome::kNoFc);
  EXPECT_EQ(st.preflight_publishes, 5u);  // at 0, 200, 400, 600, 800 ms
  EXPECT_EQ(w.node.counters().snapshots_sent, 5u);
  EXPECT_EQ(w.wall.now_us(), 1'000'000u);
  EXPECT_EQ(w.flight.ticks, 1u);
}

TEST(PlantDriverLockstep, DeclaresALateFlightControllerLostFliesOnAndResumesWhenItReturns) {
  const Scenario sc = short_flight(2.0);
  // Reading costs 200 us, so the plant's ticks take time while it flies on alone.
  PlantWorld w(sc, true, /*read_cost_us=*/200);
  w.fc.delay_us = [](std::uint64_t k) -> std::uint64_t { return k == 20 ? 120'000 : 700; };
  PlantDriverSettings s;
  s.step_timeout_ms = 100.0;
  PlantLockstepStats st;
  EXPECT_EQ(w.driver.run_lockstep(s, w.flight, w.flight_time, st), PlantOutcome::kFlown);
  // The fc comes back with a backlog of snapshots (its queue overflowed while it was away) and
  // may miss a tick more while it works through them: every loss is followed by a return.
  EXPECT_GE(st.command_timeouts, 1u);
  EXPECT_EQ(st.fc_returns, st.command_timeouts);
  EXPECT_GT(st.ticks_without_command, 0u);
  EXPECT_LT(st.ticks_without_command, last_tick(sc) - 21);
  const std::string said = w.diagnostics();
  EXPECT_NE(said.find("no rotor command for tick 20 within 100 ms"), std::string::npos) << said;
  EXPECT_NE(said.find("back in lockstep"), std::string::npos) << said;
  // Lockstep again after the return: the flight ends with the fc answering the last tick.
  EXPECT_EQ(st.final_answers, 1u);
  EXPECT_EQ(w.flight.ticks, last_tick(sc) + 1);
}

TEST(PlantDriverRealtime, AppliesCommandsInsideTheWindowAndCountsTheStaleTicks) {
  const Scenario sc = short_flight();
  PlantWorld w(sc, /*lockstep=*/false);
  // The fc answers 2 ms after each snapshot, but 8 ms after ticks 10 and 20: beyond the 6 ms
  // window those two ticks fly on the previous command (the late one applies a tick later).
  w.fc.delay_us = [](std::uint64_t k) -> std::uint64_t { return k == 10 || k == 20 ? 8000 : 2000; };
  PlantDriverSettings s;
  s.window_us = 6000;
  PlantRealtimeStats st(1000);
  EXPECT_EQ(w.driver.run_realtime(s, w.flight, st), PlantOutcome::kFlown);
  EXPECT_EQ(st.preflight_publishes, 1u);
  EXPECT_EQ(st.stale_ticks, 2u);
  EXPECT_EQ(st.publish.late_ticks(), 0u);
  EXPECT_EQ(st.window.worst_us(), 0u);
  EXPECT_EQ(w.flight.ticks, last_tick(sc) + 1);
  EXPECT_FALSE(w.node.escs().timed_out());
}

TEST(PlantDriverRealtime, TheEscsStopTheMotorsWhenTheFlightControllerDies) {
  const Scenario sc = short_flight(1.0);
  PlantWorld w(sc, /*lockstep=*/false);
  w.fc.stop_after_steps = 30;
  PlantRealtimeStats st(1000);
  EXPECT_EQ(w.driver.run_realtime(PlantDriverSettings{}, w.flight, st), PlantOutcome::kFlown);
  ASSERT_TRUE(w.flight.motors_stopped);
  // The ESC timeout (200 ms) runs from the last command, on the driver's clock, to the tick
  // that saw it expire (ticks are 10 ms apart).
  EXPECT_GE(w.flight.stop_after_last_command_us, sitl::kEscTimeout_us);
  EXPECT_LT(w.flight.stop_after_last_command_us, sitl::kEscTimeout_us + control::kTs_us);
  EXPECT_EQ(st.stale_ticks, last_tick(sc) - 30);
}

TEST(PlantDriverLockstep, SaysBusOffAndTheRestartAsTheyHappen) {
  const Scenario sc = short_flight();
  PlantWorld w(sc, true, /*read_cost_us=*/200);
  // The controller reports bus-off at once and the restart at 55 ms (error frames reach every
  // node).
  hal::CanFrame err;
  err.error = true;
  err.id = kErrClassBusOff;
  w.fc_port->send(err);
  bool restarted = false;
  w.fc.on_poll = [&](std::uint64_t now) {
    if (restarted || now < 55'000) return;
    restarted = true;
    err.id = kErrClassRestarted;
    w.fc_port->send(err);
  };
  w.fc.delay_us = [](std::uint64_t) -> std::uint64_t { return 700; };
  PlantDriverSettings s;
  s.step_timeout_ms = 50.0;
  PlantLockstepStats st;
  EXPECT_EQ(w.driver.run_lockstep(s, w.flight, w.flight_time, st), PlantOutcome::kFlown);
  EXPECT_EQ(w.errors.bus_off_events(), 1u);
  EXPECT_EQ(w.errors.restarts(), 1u);
  const std::string said = w.diagnostics();
  EXPECT_NE(said.find("mem0 is bus-off"), std::string::npos) << said;
  EXPECT_NE(said.find("mem0 restarted after bus-off"), std::string::npos) << said;
  // While bus-off the plant's port refused its snapshots: the fc saw none and sent no command;
  // the plant declared it lost, flew on, and was back in lockstep after the restart.
  EXPECT_GT(w.port.refused(), 0u);
  EXPECT_EQ(w.node.counters().send_failures, w.port.refused());
  EXPECT_EQ(st.command_timeouts, 1u);
  EXPECT_EQ(st.fc_returns, 1u);
  EXPECT_EQ(st.final_answers, 1u);
}

}  // namespace
}  // namespace windhover::tools
