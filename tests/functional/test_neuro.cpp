// The paper's claims for the adaptive neural estimators, flown in closed loop (Tables 3-6),
// and the stability matrix: every trajectory under every disturbance over ten seeds. The four
// disturbed cells of the matrix ride on the paper's flights (NeuroTables checks both on one
// campaign); the undisturbed cell flies on its own (NeuroStability).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/functional/campaign_checks.hpp"
#include "tools/lib/campaign/campaign.hpp"

namespace {

using namespace windhover;
using tools::CampaignConfig;
using tools::CampaignRow;
using tools::Experiment;

using test::find;
using test::kMaxT;
using test::kMseT;
using test::seeds;

class NeuroTables : public ::testing::TestWithParam<const char*> {};

// The neuro rows of a campaign, one per trajectory.
std::vector<CampaignRow> neuro_rows(const std::vector<CampaignRow>& rows) {
  std::vector<CampaignRow> out;
  for (const CampaignRow& r : rows) {
    if (r.estimator == estimation::Mode::kNeuro) out.push_back(r);
  }
  return out;
}

// Neuro <= nominal in every MSE_T and MAX_T cell (means over the seeds), as the paper claims
// for Tables 3-6. Equality is allowed: before the estimators are trained both fly the same
// flight, and the MAX_T of a trajectory starting 5 m off is its t = 0 error. The MAX_T bound
// allows 1e-8 m: with the rls bootstrap (the default) the estimates of the first periods are
// rls's, not the nominal values, and the start error of circular under the wind step comes out
// 2e-9 m larger (5.4797841711 against 5.4797841691 m).
// The same neuro flights are the stability matrix's row for this disturbance: no run of the ten
// seeds diverges or emits a non-finite command (test::expect_bounded_and_finite, below).
TEST_P(NeuroTables, NeuroNoWorseThanNominalInEveryTotalCell) {
  const Experiment e = *tools::experiment_from_name(GetParam());
  CampaignConfig cfg;
  cfg.estimators = {estimation::Mode::kNominal, estimation::Mode::kNeuro};
  cfg.seeds = seeds(10);
  const auto rows = tools::run_campaign(e, cfg);
  for (trajectory::Kind k : trajectory::kAllKinds) {
    const CampaignRow& nom = find(rows, k, estimation::Mode::kNominal);
    const CampaignRow& neu = find(rows, k, estimation::Mode::kNeuro);
    const std::string where = std::string(trajectory::name(k));
    EXPECT_LE(neu.stats.mean[kMseT], nom.stats.mean[kMseT]) << where;
    EXPECT_LE(neu.stats.mean[kMaxT], nom.stats.mean[kMaxT] + 1e-8) << where;
    EXPECT_EQ(neu.stats.non_finite_commands, 0u) << where;
  }
  test::expect_bounded_and_finite(neuro_rows(rows), 10);
}

INSTANTIATE_TEST_SUITE_P(PaperExperiments, NeuroTables,
                         ::testing::Values("payload-step", "payload-sine", "wind-step", "wind-sine"),
                         [](const auto& param_info) {
                           std::string n = param_info.param;
                           for (char& c : n) c = c == '-' ? '_' : c;
                           return n;
                         });

// The payload-step bounds, every row: neuro MSE_T within 10 % of the oracle floor, no worse than
// the paper's neuro value + 10 %, and no non-finite rotor command.
void expect_payload_step_bounds(const std::vector<CampaignRow>& rows) {
  for (trajectory::Kind k : trajectory::kAllKinds) {
    const CampaignRow& neu = find(rows, k, estimation::Mode::kNeuro);
    const CampaignRow& orc = find(rows, k, estimation::Mode::kOracle);
    const std::string where = std::string(trajectory::name(k));
    ASSERT_TRUE(neu.paper.has_value()) << where;
    EXPECT_LE(neu.stats.max[kMseT], 1.10 * orc.stats.mean[kMseT]) << where;
    EXPECT_GE(neu.stats.min[kMseT], 0.90 * orc.stats.mean[kMseT]) << where;
    EXPECT_LE(neu.stats.max[kMseT], 1.10 * (*neu.paper)[kMseT]) << where;
    EXPECT_EQ(neu.stats.non_finite_commands, 0u) << where;
  }
}

// Tables 3 and 4, neuro columns, every cell, two-sided: within the paper's tolerance (10 %, or
// 0.002 absolute for cells below 0.02) above and below, except the cells that knowingly
// deviate, listed here with the value they have now (mean over seeds 1..3), so drift in them is
// caught too. Why they deviate: docs/results.md (the paper's lemniscate MSE_y 0.003 is above
// its own PID cell; the Z errors of the two lemniscates are smaller than the paper's).
// Checked on the flights of NeuroPayloadStep.CloseToTheOracleAndToThePaper (the same neuro
// flights, seeds 1..3).
void expect_neuro_columns_two_sided(const std::vector<CampaignRow>& rows) {
  struct Known {
    trajectory::Kind kind;
    std::size_t cell;  // mse_x, mse_y, mse_z, mse_t, max_x, max_y, max_z, max_t
    double now;
  };
  const Known kKnown[] = {
      {trajectory::Kind::kCyclicHelical, 1, 0.014614287472556659},      // paper 0.0126
      {trajectory::Kind::kLemniscate, 1, 0.0002957581480651839},        // paper 0.0030
      {trajectory::Kind::kLemniscate, 6, 0.07652929815799088},          // paper 0.0913
      {trajectory::Kind::kHelicalLemniscate, 2, 0.0009318542668828537},  // paper 0.0034
      {trajectory::Kind::kHelicalLemniscate, 6, 0.06718214715615407},    // paper 0.1322
  };
  for (trajectory::Kind k : trajectory::kAllKinds) {
    const CampaignRow& neu = find(rows, k, estimation::Mode::kNeuro);
    ASSERT_TRUE(neu.paper.has_value());
    for (std::size_t c = 0; c < neu.stats.mean.size(); ++c) {
      const std::string where = std::string(trajectory::name(k)) + " " + tools::kMetricKeys[c];
      const double ours = neu.stats.mean[c];
      const Known* known = nullptr;
      for (const Known& kn : kKnown) {
        if (kn.kind == k && kn.cell == c) known = &kn;
      }
      if (known != nullptr) {
        EXPECT_FALSE(paper::within_paper_tolerance(ours, (*neu.paper)[c])) << where << ": now agrees, unlist it";
        EXPECT_NEAR(ours, known->now, 0.02 * known->now) << where << " drifted";
      } else {
        EXPECT_TRUE(paper::within_paper_tolerance(ours, (*neu.paper)[c]))
            << where << ": ours " << ours << ", paper " << (*neu.paper)[c];
      }
    }
  }
}

// Payload step under the default schedule (period: the one that fits the Cortex-M7's period,
// estimation/schedule.hpp): the bounds above, and every cell of the neuro columns two-sided
// (above), on one set of flights.
TEST(NeuroPayloadStep, CloseToTheOracleAndToThePaper) {
  const Experiment e = *tools::experiment_from_name("payload-step");
  CampaignConfig cfg;
  cfg.estimators = {estimation::Mode::kNeuro, estimation::Mode::kOracle};
  cfg.seeds = seeds(3);
  const auto rows = tools::run_campaign(e, cfg);
  expect_payload_step_bounds(rows);
  expect_neuro_columns_two_sided(rows);
}

// The same bounds under the coarse schedule (4 whole-batch units per period, the default before
// the period schedule; docs/timing.md), which stays selectable.
TEST(NeuroPayloadStep, CoarseScheduleStaysCloseToTheOracleAndToThePaper) {
  const Experiment e =
      tools::load_experiment(std::string(WINDHOVER_SOURCE_DIR) + "/tools/scenarios/timing/payload-step-coarse.toml");
  ASSERT_EQ(e.base.estimator_settings.schedule, estimation::Schedule::kCoarse);
  CampaignConfig cfg;
  cfg.estimators = {estimation::Mode::kNeuro, estimation::Mode::kOracle};
  cfg.seeds = seeds(3);
  cfg.override_grid = true;
  expect_payload_step_bounds(tools::run_campaign(e, cfg));
}

// No run diverges or emits a non-finite command: all trajectories x {none, payload step,
// payload sine, wind step, wind sine} x 10 seeds, neuro estimator. "Diverges" = the tracking
// error ever exceeds 6 m (the largest start error is 5.48 m) or a network had to be reset.
// The four disturbed rows are checked on NeuroTables' flights of the paper's experiments (the
// same disturbances, grid and seeds); the undisturbed row here.
TEST(NeuroStability, UndisturbedEveryTrajectoryEverySeedStaysBoundedAndFinite) {
  Experiment e;
  e.name = "none";
  e.payload = sitl::PayloadProfile::kNone;
  e.wind = sitl::WindProfile::kNone;
  CampaignConfig cfg;
  cfg.estimators = {estimation::Mode::kNeuro};
  cfg.seeds = seeds(10);
  test::expect_bounded_and_finite(tools::run_campaign(e, cfg), 10);
}

}  // namespace
