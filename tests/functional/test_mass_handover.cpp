// The Z integrator's hand-over (docs/model.md): with a plant 20 % heavier than the firmware
// believes and no bootstrap, the collective u1 is continuous when the trained mass estimate
// takes over, and the flight tracks better than with the paper's law, which jumps there and
// climbs.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tools/lib/runner/lockstep_flight.hpp"

namespace {

using namespace windhover;

struct Sample {
  double u1 = 0.0;
  bool learned = false;
};

class Recorder final : public tools::RunObserver {
 public:
  void on_tick(const tools::TickRecord& r) override {
    if (r.fc != nullptr) samples.push_back({static_cast<double>(r.fc->u[0]), r.fc->estimates.mass_learned});
  }
  std::vector<Sample> samples;
};

struct Flown {
  tools::RunResult result;
  std::vector<Sample> samples;
  std::size_t switch_tick = 0;  ///< first tick whose mass estimate came from the network
};

Flown fly(bool handover) {
  tools::Scenario sc;
  sc.trajectory = trajectory::Kind::kHelical;
  sc.payload = sitl::PayloadProfile::kNone;
  sc.estimator = estimation::Mode::kNeuro;
  sc.plant = sitl::scaled(sc.plant, sitl::AirframeScale{1.2});
  sc.estimator_settings.mass_handover = handover;
  // The nominal mass covers the collection (the paper's rule): the hand-over is what then
  // bridges to the trained estimate (with a bootstrap the blend does, test_bootstrap.cpp).
  sc.estimator_settings.bootstrap = estimation::Bootstrap::kNone;
  Recorder rec;
  Flown f;
  f.result = tools::run_scenario(sc, &rec);
  f.samples = rec.samples;
  for (std::size_t k = 0; k < f.samples.size(); ++k) {
    if (f.samples[k].learned) {
      f.switch_tick = k;
      break;
    }
  }
  return f;
}

TEST(MassHandover, CollectiveIsContinuousWhenTheTrainedEstimateTakesOver) {
  const Flown on = fly(true);
  const Flown off = fly(false);
  ASSERT_GT(on.switch_tick, 200u);  // after the 2 s of collection
  ASSERT_EQ(on.switch_tick, off.switch_tick);  // the same flight up to the switch
  EXPECT_EQ(on.result.fc.mass_handovers, 1u);
  EXPECT_EQ(off.result.fc.mass_handovers, 0u);
  const std::size_t k = on.switch_tick;
  const double before = on.samples[k - 1].u1;
  EXPECT_EQ(before, off.samples[k - 1].u1);
  const double step_on = std::fabs(on.samples[k].u1 - before) / before;
  const double step_off = std::fabs(off.samples[k].u1 - before) / before;
  // The paper's law adds the learnt 20 % on top of the integrator's share; the hand-over keeps
  // the collective where the integrator had brought it.
  EXPECT_GT(step_off, 0.10) << "u1 " << before << " -> " << off.samples[k].u1;
  EXPECT_LT(step_on, 0.01) << "u1 " << before << " -> " << on.samples[k].u1;
  EXPECT_LT(on.result.metrics.mse_t, off.result.metrics.mse_t);
}

// On by default since issue 23 (a vehicle whose mass is not known exactly); the paper's law
// as printed stays selectable (--mass-handover off, mass_handover = false).
TEST(MassHandover, OnByDefault) {
  EXPECT_TRUE(app::FlightConfig{}.mass_handover);
  EXPECT_TRUE(tools::flight_config(tools::Scenario{}).mass_handover);
  tools::Scenario paper;
  paper.estimator_settings.mass_handover = false;
  EXPECT_FALSE(tools::flight_config(paper).mass_handover);
}

}  // namespace
