// The bootstrap of the neural estimators' collection (issue 23; estimation/bootstrap.hpp): a
// vehicle that takes off with three times the mass the firmware believes. With --bootstrap rls
// the classic estimator carries it from the first period, and the trained networks take over
// without a step in the collective u1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "tools/lib/runner/lockstep_flight.hpp"

namespace {

using namespace windhover;

struct Sample {
  double t_s = 0.0;
  double z_m = 0.0;
  double ref_z_m = 0.0;
  double u1 = 0.0;
  double share = 0.0;  ///< the mass network's share of the estimate
  bool commanded = false;
};

class Recorder final : public tools::RunObserver {
 public:
  void on_tick(const tools::TickRecord& r) override {
    Sample s;
    s.t_s = r.t_s;
    s.z_m = r.state.pos_m[2];
    s.ref_z_m = r.reference_m[2];
    if (r.fc != nullptr) {
      s.u1 = static_cast<double>(r.fc->u[0]);
      s.share = static_cast<double>(r.fc->estimates.mass_network_share);
      s.commanded = r.fc->commanded;
    }
    samples.push_back(s);
  }
  std::vector<Sample> samples;
};

struct Flown {
  tools::RunResult result;
  std::vector<Sample> samples;
};

Flown fly(trajectory::Kind traj, estimation::Mode mode, estimation::Bootstrap bootstrap) {
  tools::Scenario sc;
  sc.trajectory = traj;
  sc.payload = sitl::PayloadProfile::kNone;
  sc.estimator = mode;
  sc.estimator_settings.bootstrap = bootstrap;
  sc.plant = sitl::scaled(sc.plant, sitl::AirframeScale{3.0});  // three times the believed mass
  Recorder rec;
  Flown f;
  f.result = tools::run_scenario(sc, &rec);
  f.samples = rec.samples;
  return f;
}

/// The deepest sink below the reference in the first 3 s beyond the start's own vertical error
/// [m] (tools/scripts/campaign/takeoff_mismatch.py measures the same): max over t <= 3 s of
/// (z_ref - z) - max(0, z_ref(0) - z(0)), at least 0.
double sink_m(const std::vector<Sample>& s) {
  const double start = std::max(0.0, s.front().ref_z_m - s.front().z_m);
  double worst = 0.0;
  for (const Sample& x : s) {
    if (x.t_s > 3.0 + 1e-9) break;
    worst = std::max(worst, x.ref_z_m - x.z_m - start);
  }
  return worst;
}

// Issue 23's bound on the four trajectories that start on their reference (linear and circular
// start 5 m below it; the script's table has all six): neuro with the rls bootstrap sinks less
// than 1.5 m and its MSE_T is within 20 % of rls alone. Without a bootstrap the networks fly
// the nominal 0.52 kg for their collection and the vehicle sinks further than that.
TEST(Bootstrap, TakeOffWithThreeTimesTheMassRlsBootstrapSinksLessThanOneAndAHalfMetres) {
  for (const trajectory::Kind k : {trajectory::Kind::kHelical, trajectory::Kind::kCyclicHelical,
                                   trajectory::Kind::kLemniscate, trajectory::Kind::kHelicalLemniscate}) {
    const char* where = trajectory::name(k).data();
    const Flown boot = fly(k, estimation::Mode::kNeuro, estimation::Bootstrap::kRls);
    const Flown rls = fly(k, estimation::Mode::kRls, estimation::Bootstrap::kNone);
    const Flown none = fly(k, estimation::Mode::kNeuro, estimation::Bootstrap::kNone);
    EXPECT_LT(sink_m(boot.samples), 1.5) << where;
    EXPECT_LE(boot.result.metrics.mse_t, 1.2 * rls.result.metrics.mse_t) << where;
    EXPECT_GT(sink_m(none.samples), 1.5) << where;
    EXPECT_EQ(boot.result.estimators.mass.offline_trainings, 1u) << where;  // the networks did train
    EXPECT_EQ(boot.result.estimator_resets, 0u) << where;
  }
}

// The hand-over from the rls bootstrap to the trained mass network: a linear blend over 50
// periods (0.5 s). Around it (from 1 s before the network's share leaves 0 to 1 s after it
// reaches 1) no period changes u1 by more than 1 % of the collective that holds the vehicle,
// and the largest change is no larger than 1.5 times the largest of the second before the blend
// (the flight's own variation while it tracks the reference).
TEST(Bootstrap, CollectiveHasNoStepWhenTheTrainedNetworkTakesOver) {
  const Flown f = fly(trajectory::Kind::kHelicalLemniscate, estimation::Mode::kNeuro, estimation::Bootstrap::kRls);
  const std::vector<Sample>& s = f.samples;
  std::size_t first = 0, full = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (first == 0 && s[k].share > 0.0) first = k;
    if (full == 0 && s[k].share >= 1.0) full = k;
  }
  ASSERT_GT(first, 200u);  // after the 2 s of collection
  ASSERT_EQ(full, first + 49);
  const auto max_step = [&s](std::size_t from, std::size_t to) {
    double m = 0.0;
    for (std::size_t k = from + 1; k <= to && k < s.size(); ++k) {
      if (s[k].commanded && s[k - 1].commanded) m = std::max(m, std::fabs(s[k].u1 - s[k - 1].u1));
    }
    return m;
  };
  const double around = max_step(first - 100, full + 100);
  const double before = max_step(first - 200, first - 100);
  const double hover_u1 = 3.0 * 0.52 * 9.81 / control::VehicleParams{}.thrust_coeff_Ns2;
  RecordProperty("max_du1_around_switch", std::to_string(around));
  RecordProperty("max_du1_before", std::to_string(before));
  EXPECT_LT(around, 0.01 * hover_u1) << "max |du1| " << around << " against u1 " << hover_u1;
  EXPECT_LE(around, 1.5 * before) << "max |du1| around the switch " << around << ", before it " << before;
}

TEST(Bootstrap, DefaultsAreTheRlsBootstrapAndTheZHandOver) {
  EXPECT_EQ(tools::flight_config(tools::Scenario{}).estimators.bootstrap, estimation::Bootstrap::kRls);
  EXPECT_EQ(app::FlightConfig{}.estimators.bootstrap, estimation::Bootstrap::kRls);
  EXPECT_TRUE(app::FlightConfig{}.mass_handover);
  EXPECT_TRUE(tools::flight_config(tools::Scenario{}).mass_handover);
}

}  // namespace
