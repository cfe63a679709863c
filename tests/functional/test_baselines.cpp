// The classic baselines (dob, rls) flown in closed loop: the stability matrix over the same
// grid as the neural estimators' (every trajectory x {none, payload step, payload sine, wind
// step, wind sine} x seeds), and the checks that they act on the disturbances at all.
//
// CI flies seeds 1..3 (every seed, also where it changes nothing); the full grid of 10 seeds:
//   WINDHOVER_STABILITY_SEEDS=10 ctest --test-dir build -R BaselineStability
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

#include "tests/functional/campaign_checks.hpp"
#include "tools/lib/campaign/campaign.hpp"
#include "tools/lib/runner/summary.hpp"

namespace {

using namespace windhover;
using tools::CampaignConfig;
using tools::CampaignRow;
using tools::Experiment;

using test::find;
using test::kMaxT;
using test::kMseT;
using test::kMseZ;
using test::seeds;

std::uint64_t stability_seeds() {
  const char* s = std::getenv("WINDHOVER_STABILITY_SEEDS");
  const long n = s != nullptr ? std::strtol(s, nullptr, 10) : 0;
  return n >= 1 && n <= 100 ? static_cast<std::uint64_t>(n) : 3u;
}

struct Case {
  const char* name;
  estimation::Mode mode;
  sitl::PayloadProfile payload;
  sitl::WindProfile wind;
};

class BaselineStability : public ::testing::TestWithParam<Case> {};

// "Diverges" as for NeuroStability: the tracking error ever above 6 m (the largest start error
// is 5.48 m), a non-finite rotor command, or an estimator state reset by its protection.
TEST_P(BaselineStability, EveryTrajectoryEverySeedStaysBoundedAndFinite) {
  const Case c = GetParam();
  Experiment e;
  e.name = c.name;
  e.payload = c.payload;
  e.wind = c.wind;
  CampaignConfig cfg;
  cfg.estimators = {c.mode};
  const std::uint64_t n = stability_seeds();
  cfg.seeds = seeds(n);
  cfg.all_seeds = true;
  test::expect_bounded_and_finite(tools::run_campaign(e, cfg), n);
}

constexpr auto kNone = sitl::PayloadProfile::kNone;
constexpr auto kCalm = sitl::WindProfile::kNone;

INSTANTIATE_TEST_SUITE_P(
    AllDisturbances, BaselineStability,
    ::testing::Values(
        Case{"dob_none", estimation::Mode::kDob, kNone, kCalm},
        Case{"dob_payload_step", estimation::Mode::kDob, sitl::PayloadProfile::kStep, kCalm},
        Case{"dob_payload_sine", estimation::Mode::kDob, sitl::PayloadProfile::kSine, kCalm},
        Case{"dob_wind_step", estimation::Mode::kDob, kNone, sitl::WindProfile::kStep},
        Case{"dob_wind_sine", estimation::Mode::kDob, kNone, sitl::WindProfile::kSine},
        Case{"rls_none", estimation::Mode::kRls, kNone, kCalm},
        Case{"rls_payload_step", estimation::Mode::kRls, sitl::PayloadProfile::kStep, kCalm},
        Case{"rls_payload_sine", estimation::Mode::kRls, sitl::PayloadProfile::kSine, kCalm},
        Case{"rls_wind_step", estimation::Mode::kRls, kNone, sitl::WindProfile::kStep},
        Case{"rls_wind_sine", estimation::Mode::kRls, kNone, sitl::WindProfile::kSine}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

// Each baseline compensates: under the payload step its MSE_z and MSE_T are below nominal's in
// every row (the estimators see what the controller without them cannot).
TEST(BaselinePayloadStep, BothBaselinesBeatNominalOnZ) {
  const Experiment e = *tools::experiment_from_name("payload-step");
  CampaignConfig cfg;
  cfg.estimators = {estimation::Mode::kNominal, estimation::Mode::kDob, estimation::Mode::kRls};
  cfg.seeds = seeds(1);
  cfg.override_grid = true;
  const auto rows = tools::run_campaign(e, cfg);
  for (trajectory::Kind k : trajectory::kAllKinds) {
    const CampaignRow& nom = find(rows, k, estimation::Mode::kNominal);
    for (estimation::Mode m : {estimation::Mode::kDob, estimation::Mode::kRls}) {
      const CampaignRow& b = find(rows, k, m);
      const std::string where = std::string(trajectory::name(k)) + " " + std::string(estimation::name(m));
      EXPECT_LT(b.stats.mean[kMseZ], 0.5 * nom.stats.mean[kMseZ]) << where;
      EXPECT_LT(b.stats.mean[kMseT], nom.stats.mean[kMseT]) << where;
    }
  }
}

// One flight of each baseline reports its counters in the run's JSON (windhover-sim --json):
// every commanded period is a sample or a counted drop, nothing was reset.
TEST(BaselineCounters, EveryPeriodIsUsedOrCountedAndReachesTheJson) {
  for (estimation::Mode m : {estimation::Mode::kDob, estimation::Mode::kRls}) {
    tools::Scenario sc;
    sc.estimator = m;
    sc.payload = sitl::PayloadProfile::kStep;
    sc.wind = sitl::WindProfile::kStep;
    sc.seed = 3;
    const tools::RunResult r = tools::run_scenario(sc);
    const std::string where(estimation::name(m));
    const estimation::BaselineCounters& c = r.baseline;
    for (const estimation::BaselineChannelCounters* ch : {&c.mass, &c.dist_x, &c.dist_y}) {
      // A snapshot without a commanded period before it (the first one) holds the estimates.
      EXPECT_EQ(ch->samples + ch->singular + ch->implausible + ch->non_finite_targets + c.held_ticks,
                r.fc.snapshots)
          << where;
      EXPECT_GT(ch->samples, r.fc.snapshots * 9 / 10) << where;  // mass: the start-up transient drops ~50
      EXPECT_EQ(ch->resets_non_finite, 0u) << where;
    }
    const nlohmann::json j = tools::run_json(sc, r);
    ASSERT_TRUE(j.contains("estimators")) << where;
    EXPECT_EQ(j["estimators"]["mass"]["samples"], c.mass.samples) << where;
    EXPECT_EQ(j["estimators"]["dist_x"]["dropped_implausible"], c.dist_x.implausible) << where;
  }
}

}  // namespace
