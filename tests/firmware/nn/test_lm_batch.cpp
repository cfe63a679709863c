// Levenberg-Marquardt batch trainer: it fits a function within bounded work units, one unit per
// call advances one phase step, every fine cut gives the same weights, and the next unit's
// cost is counted from its rows. (The window trainer: test_lm_window.cpp.)
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "tests/firmware/nn/lm_test_samples.hpp"

namespace {

using windhover::nn::BatchTrainer;
using windhover::nn::LmConfig;
using windhover::nn::test::sine_samples;
using windhover::nn::test::Small;
using windhover::nn::test::Tiny;

TEST(BatchTrainer, FitsInBoundedUnitsAndLowersTheError) {
  const auto samples = sine_samples(60);
  Small net;
  net.initialize(9);
  BatchTrainer<Small, 16> batch;  // 60 rows: 4 accumulate units + 1 solve + 4 trial units
  LmConfig cfg;
  cfg.max_epochs = 40;
  batch.start(net, samples.data(), 60, cfg);
  int ticks = 0;
  while (!batch.work(2)) {
    ++ticks;
    ASSERT_LT(ticks, 10000) << "batch training did not finish";
  }
  EXPECT_GT(batch.stats().epochs, 5);
  EXPECT_LT(batch.stats().sse_final, 0.01 * batch.stats().sse_initial);
  EXPECT_DOUBLE_EQ(windhover::nn::sum_squared_error(net, samples.data(), 60),
                   batch.stats().sse_final);
  EXPECT_LT(batch.stats().sse_final, 0.05) << "initial " << batch.stats().sse_initial;
}

TEST(BatchTrainer, OneUnitPerCallAdvancesOnePhaseStep) {
  const auto samples = sine_samples(32);
  Tiny net;
  net.initialize(9);
  BatchTrainer<Tiny, 16> batch;
  batch.start(net, samples.data(), 32, LmConfig{});
  using Phase = BatchTrainer<Tiny, 16>::Phase;
  EXPECT_EQ(batch.phase(), Phase::kAccumulate);
  batch.work(1);  // rows 0..15
  EXPECT_EQ(batch.phase(), Phase::kAccumulate);
  batch.work(1);  // rows 16..31: J'J complete
  EXPECT_EQ(batch.phase(), Phase::kSolve);
  batch.work(1);
  EXPECT_EQ(batch.phase(), Phase::kTrial);
}

// The fine cut (row by row, a resumable LDL' in column blocks) gives the same weights for
// every cut, finishes, and fits as well as the coarse cut (same epochs, last digits apart).
TEST(BatchTrainer, FineCutGivesTheSameWeightsForEveryCut) {
  const auto samples = sine_samples(60);
  LmConfig cfg;
  cfg.max_epochs = 40;
  auto train = [&](const windhover::nn::BatchSchedule& sch, int units, int& calls) {
    Small net;
    net.initialize(9);
    BatchTrainer<Small, 16> batch;
    batch.start(net, samples.data(), 60, cfg, sch);
    calls = 0;
    while (!batch.work(units)) {
      ++calls;
      EXPECT_LT(calls, 200000) << "fine training did not finish";
      if (calls >= 200000) break;
    }
    EXPECT_DOUBLE_EQ(windhover::nn::sum_squared_error(net, samples.data(), 60), batch.stats().sse_final);
    return std::make_pair(net.params(), batch.stats());
  };
  int c1 = 0, c2 = 0, c3 = 0, c0 = 0;
  const auto [w1, s1] = train({1, 1, 50}, 1, c1);
  const auto [w2, s2] = train({5, 7, 400}, 2, c2);
  const auto [w3, s3] = train({16, 16, 1000000}, 3, c3);
  EXPECT_EQ(w1, w2);
  EXPECT_EQ(w1, w3);
  EXPECT_EQ(s1.epochs, s3.epochs);
  EXPECT_GT(c1, c2);
  EXPECT_GT(c2, c3);
  const auto [w0, s0] = train({}, 2, c0);
  EXPECT_EQ(s0.epochs, s1.epochs);
  EXPECT_NEAR(s1.sse_final, s0.sse_final, 1e-6 * s0.sse_initial);
  EXPECT_LT(s1.sse_final, 0.05);
  // Packing (tick_budget > 0) makes the end of each pass a unit of its own: same weights.
  windhover::nn::BatchSchedule packed{4, 10, 300};
  packed.tick_budget = 1;
  int c4 = 0;
  const auto [w4, s4] = train(packed, 1, c4);
  EXPECT_EQ(w4, w1);
  EXPECT_EQ(s4.epochs, s1.epochs);
}

// Packing: the cost of the next unit is counted from its rows and multiply-adds (the same
// every time), and the end of a pass is a unit of its own, priced apart.
TEST(BatchTrainer, NextUnitCostCountsRowsAndTheEndOfAPass) {
  const auto samples = sine_samples(12);
  LmConfig cfg;
  Small net;
  net.initialize(9);
  using Trainer = BatchTrainer<Small, 16>;
  Trainer batch;
  windhover::nn::BatchSchedule sch{5, 7, 100};
  sch.tick_budget = 1;
  const windhover::nn::UnitCosts c{31'000, 190'000, 2'800, 55'000, 7};  // estimation::WorkCosts::batch
  batch.start(net, samples.data(), 12, cfg, sch);
  EXPECT_EQ(batch.next_unit_cost(c), 5 * c.accumulate_row);
  batch.work(2);  // rows 0..9
  EXPECT_EQ(batch.next_unit_cost(c), 2 * c.accumulate_row);  // rows 10, 11; the end deferred
  batch.work(1);
  EXPECT_EQ(batch.phase(), Trainer::Phase::kAccumulate);
  EXPECT_EQ(batch.next_unit_cost(c), c.accumulate_end);
  batch.work(1);
  ASSERT_EQ(batch.phase(), Trainer::Phase::kSolve);
  EXPECT_GE(batch.next_unit_cost(c), 100 * c.factor_mac);
}

}  // namespace
