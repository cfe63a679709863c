// The flight task's two entry points (FlightTask::control_part, learning_part; docs/timing.md,
// "Pre-emptible learning"): stepped as control then learning they fly step()'s flight bit for
// bit; a learning that is given less than its budget falls behind without a late or missing
// command, counted; and a control part that pre-empts the learning half-way reads the weights
// published before that learning began, never the ones being trained.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <vector>

#include "firmware/app/flight_task.hpp"
#include "hal/mem/memory_bus.hpp"
#include "hal/mem/sim_clock.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"

namespace {

using namespace windhover;

tools::Scenario neuro_scenario() {
  tools::Scenario sc;
  sc.payload = sitl::PayloadProfile::kStep;
  sc.wind = sitl::WindProfile::kStep;
  sc.estimator = estimation::Mode::kNeuro;
  sc.seed = 7;
  return sc;
}

/// What one tick's control part produced (compared bit for bit).
struct TickOut {
  bool commanded = false;
  std::array<std::int16_t, 4> esc{};
  control::RotorSpeeds omega{};
  estimation::Estimates est{};
};

bool same(const TickOut& a, const TickOut& b) {
  return a.commanded == b.commanded && a.esc == b.esc &&
         std::memcmp(a.omega.data(), b.omega.data(), sizeof a.omega) == 0 &&
         std::memcmp(&a.est.mass_kg, &b.est.mass_kg, sizeof a.est.mass_kg) == 0 &&
         std::memcmp(&a.est.dist_x_mps2, &b.est.dist_x_mps2, sizeof a.est.dist_x_mps2) == 0 &&
         std::memcmp(&a.est.dist_y_mps2, &b.est.dist_y_mps2, sizeof a.est.dist_y_mps2) == 0 &&
         a.est.mass_learned == b.est.mass_learned;
}

/// The plant and the flight task on an in-memory bus, ticked by hand: tick() publishes the
/// snapshot of t_k, runs the control part, hands the command to the ESCs and integrates.
class Rig {
 public:
  explicit Rig(const tools::Scenario& sc)
      : bus_(clock_),
        plant_port_(bus_.attach()),
        fc_port_(bus_.attach()),
        rig_(sc),
        node_(rig_.plant(), *plant_port_, /*publish_truth=*/false),
        fc_(std::make_unique<app::FlightTask>(tools::flight_config(sc), *fc_port_)) {}

  /// One period with the control part given by control (control_part(), or step()).
  TickOut tick(const std::function<void(app::FlightTask&)>& control) {
    clock_.set_us(k_ * 10'000u);
    node_.publish();
    control(*fc_);
    node_.receive();
    node_.advance(clock_.now_us());
    ++k_;
    const app::FlightTelemetry& t = fc_->telemetry();
    return {t.commanded, t.esc_cmd, t.omega_radps, t.estimates};
  }
  app::FlightTask& fc() { return *fc_; }

 private:
  hal::SimClock clock_;
  hal::MemoryBus bus_;
  hal::MemoryBus::Port* plant_port_;
  hal::MemoryBus::Port* fc_port_;
  tools::PlantRig rig_;
  sitl::PlantNode node_;
  std::unique_ptr<app::FlightTask> fc_;
  std::uint64_t k_ = 0;
};

constexpr int kTicks = 800;  // 8 s: collection, the three offline trainings, online learning

TEST(LearningSplit, ControlThenLearningIsStepBitForBit) {
  Rig a(neuro_scenario());
  Rig b(neuro_scenario());
  int differing = 0;
  for (int k = 0; k < kTicks; ++k) {
    const TickOut sa = a.tick([](app::FlightTask& fc) { fc.step(); });
    const TickOut sb = b.tick([](app::FlightTask& fc) {
      fc.control_part();
      EXPECT_EQ(fc.learning_queued(), 1u);
      EXPECT_TRUE(fc.learning_part());
    });
    differing += same(sa, sb) ? 0 : 1;
  }
  EXPECT_EQ(differing, 0);
  const estimation::BankCounters ca = a.fc().estimator().bank().snapshot_counters();
  const estimation::BankCounters cb = b.fc().estimator().bank().snapshot_counters();
  EXPECT_EQ(std::memcmp(&ca.mass, &cb.mass, sizeof ca.mass), 0);
  EXPECT_EQ(std::memcmp(&ca.dist_y, &cb.dist_y, sizeof ca.dist_y), 0);
  EXPECT_EQ(ca.batch_units, cb.batch_units);
  // The flight really learnt: trained networks stepping online.
  EXPECT_EQ(cb.mass.offline_trainings, 1u);
  EXPECT_EQ(cb.dist_y.offline_trainings, 1u);
  EXPECT_GT(cb.mass.online_steps, 200u);
  EXPECT_EQ(b.fc().counters().learning_behind, 0u);
  EXPECT_EQ(b.fc().counters().learning_dropped, 0u);
}

TEST(LearningSplit, LearningThatFallsBehindIsCountedAndNoCommandIsMissed) {
  // The learning gets one period's work every third tick: the queue (depth 2) fills and the
  // periods it cannot take are dropped; the control part runs every tick all the same.
  Rig r(neuro_scenario());
  std::uint64_t learnt = 0;
  std::uint64_t commanded = 0;
  std::uint64_t max_queued = 0;
  for (int k = 0; k < kTicks; ++k) {
    const TickOut s = r.tick([&](app::FlightTask& fc) {
      fc.control_part();
      max_queued = std::max<std::uint64_t>(max_queued, fc.learning_queued());
      if (k % 3 == 2) learnt += fc.learning_part() ? 1u : 0u;
    });
    commanded += s.commanded ? 1u : 0u;
    for (const Real w : s.omega) ASSERT_TRUE(std::isfinite(w)) << "tick " << k;
  }
  const app::FlightCounters& c = r.fc().counters();
  EXPECT_EQ(commanded, static_cast<std::uint64_t>(kTicks)) << "a command every tick";
  EXPECT_EQ(c.missed_snapshots, 0u);
  EXPECT_EQ(max_queued, app::FlightTask::kLearningQueueDepth);
  EXPECT_EQ(learnt, static_cast<std::uint64_t>(kTicks / 3));
  // Every period is learnt, dropped or still waiting.
  EXPECT_EQ(learnt + c.learning_dropped + r.fc().learning_queued(), static_cast<std::uint64_t>(kTicks));
  // From the second tick on, every control part finds periods waiting.
  EXPECT_EQ(c.learning_behind, static_cast<std::uint64_t>(kTicks - 1));
  EXPECT_GT(c.learning_dropped, 0u);
}

/// Runs the next tick's control part in the middle of a learning part: at the second stage
/// boundary of the learning (after the mass network's online step, or the first offline unit),
/// as the image's SysTick pre-empts its main loop.
class PreemptingProbe final : public hal::StageProbe {
 public:
  void begin_tick() noexcept override {}
  void end_tick() noexcept override {}
  void enter(hal::Stage s) noexcept override {
    if (!in_learning || nested_ || fired_) return;
    if (!after_command(s) || ++boundaries_ < 2) return;
    fired_ = true;
    nested_ = true;
    preempt();
    nested_ = false;
  }
  void arm() noexcept {
    in_learning = true;
    boundaries_ = 0;
    fired_ = false;
  }
  [[nodiscard]] bool fired() const noexcept { return fired_; }
  bool in_learning = false;
  std::function<void()> preempt;

 private:
  static bool after_command(hal::Stage s) noexcept {
    return s == hal::Stage::kMassLearn || s == hal::Stage::kDistXLearn ||
           s == hal::Stage::kDistYLearn || s == hal::Stage::kTrainAccumulate ||
           s == hal::Stage::kTrainSolve || s == hal::Stage::kTrainTrial;
  }
  int boundaries_ = 0;
  bool fired_ = false;
  bool nested_ = false;
};

TEST(LearningSplit, ControlPreemptingTheLearningReadsOnlyPublishedWeights) {
  // Reference: the learning of period k runs whole after the control part of tick k + 1.
  // Pre-empted: the learning of period k starts before, and the control part of tick k + 1
  // interrupts it half-way (the mass network already stepped in its shadow copy). With the
  // weights published at the end of a learning only, both flights are the same bit for bit.
  Rig ref(neuro_scenario());
  std::vector<TickOut> ref_out;
  ref_out.push_back(ref.tick([](app::FlightTask& fc) { fc.control_part(); }));
  for (int k = 1; k < kTicks; ++k) {
    ref_out.push_back(ref.tick([](app::FlightTask& fc) {
      fc.control_part();
      EXPECT_TRUE(fc.learning_part());  // period k - 1
    }));
  }

  Rig pre(neuro_scenario());
  PreemptingProbe probe;
  pre.fc().set_stage_probe(&probe);
  std::vector<TickOut> pre_out;
  pre_out.push_back(pre.tick([](app::FlightTask& fc) { fc.control_part(); }));
  int shadow_ahead = 0;  // pre-emptions that found the mass network's shadow already changed
  int k = 1;
  probe.preempt = [&] {
    const estimation::EstimatorBank& bank = pre.fc().estimator().bank();
    shadow_ahead += bank.mass().net().params() != bank.mass().published(bank.published_slot()).params() ? 1 : 0;
    pre_out.push_back(pre.tick([](app::FlightTask& fc) { fc.control_part(); }));
  };
  int preempted = 0;
  while (k < kTicks) {
    const std::size_t before = pre_out.size();
    probe.arm();
    EXPECT_TRUE(pre.fc().learning_part());  // period k - 1, pre-empted by tick k
    probe.in_learning = false;
    if (probe.fired()) {
      ++preempted;
    } else {
      // Nothing to pre-empt at (no learning stage in this job): tick k after it.
      pre_out.push_back(pre.tick([](app::FlightTask& fc) { fc.control_part(); }));
    }
    ASSERT_EQ(pre_out.size(), before + 1);
    ++k;
  }
  pre.fc().set_stage_probe(nullptr);

  ASSERT_EQ(pre_out.size(), ref_out.size());
  int differing = 0;
  for (std::size_t i = 0; i < ref_out.size(); ++i) differing += same(ref_out[i], pre_out[i]) ? 0 : 1;
  EXPECT_EQ(differing, 0);
  std::printf("pre-emptions %d of %d learning parts, %d with the mass network's shadow ahead\n",
              preempted, kTicks - 1, shadow_ahead);
  EXPECT_GT(preempted, kTicks / 2);
  // The pre-emptions really fell inside updates: the shadow had moved on in many of them.
  EXPECT_GT(shadow_ahead, 100);
  EXPECT_EQ(pre.fc().estimator().bank().snapshot_counters().mass.offline_trainings, 1u);
  EXPECT_EQ(pre.fc().counters().learning_dropped, 0u);
  EXPECT_GT(pre.fc().counters().learning_behind, static_cast<std::uint64_t>(kTicks / 2));
}

}  // namespace
