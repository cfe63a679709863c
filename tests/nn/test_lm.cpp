// Levenberg-Marquardt trainers: the N x N and P x P forms give the same step, the batch
// trainer fits a function within bounded work units, and mu adapts as trainlm's does.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "firmware/nn/batch_trainer.hpp"
#include "firmware/nn/mlp.hpp"
#include "firmware/nn/window_trainer.hpp"

namespace {

using windhover::nn::BatchTrainer;
using windhover::nn::LmConfig;
using windhover::nn::LmOutcome;
using windhover::nn::Sample;
using windhover::nn::WindowTrainer;

using Tiny = windhover::nn::Mlp<double, 1, 3>;   // P = 3 * 3 + 1 = 10
using Small = windhover::nn::Mlp<double, 1, 8>;  // P = 25

std::vector<Sample<double, 1>> sine_samples(int n) {
  std::vector<Sample<double, 1>> s(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double x = -1.0 + 2.0 * i / (n - 1);
    s[static_cast<std::size_t>(i)].x << x;
    s[static_cast<std::size_t>(i)].target = 0.8 * std::sin(2.5 * x);
  }
  return s;
}

TEST(WindowTrainer, SampleFormAndNormalFormGiveTheSameStep) {
  static_assert(WindowTrainer<Tiny, 4>::kSampleForm, "4 < P: N x N form");
  static_assert(!WindowTrainer<Tiny, 16>::kSampleForm, "16 >= P: P x P form");
  const auto samples = sine_samples(4);
  Tiny a, b;
  a.initialize(3);
  b = a;
  WindowTrainer<Tiny, 4> small;
  WindowTrainer<Tiny, 16> big;  // the 4 samples padded with zero rows
  LmConfig cfg;
  const auto ra = small.iterate(a, samples.data(), 4, cfg);
  const auto rb = big.iterate(b, samples.data(), 4, cfg);
  ASSERT_EQ(ra.outcome, LmOutcome::kImproved);
  ASSERT_EQ(rb.outcome, LmOutcome::kImproved);
  EXPECT_EQ(ra.trials, rb.trials);
  for (int p = 0; p < Tiny::kParams; ++p) EXPECT_NEAR(a.params()(p), b.params()(p), 1e-9) << p;
  EXPECT_LT(ra.sse_after, ra.sse_before);
}

TEST(WindowTrainer, FitsTheWindowInAFewIterations) {
  const auto samples = sine_samples(6);
  Tiny net;
  net.initialize(11);
  WindowTrainer<Tiny, 6> t;
  double first = 0, last = 0;
  for (int k = 0; k < 20; ++k) {
    const auto r = t.iterate(net, samples.data(), 6, LmConfig{});
    if (k == 0) first = r.sse_before;
    last = r.sse_after;
  }
  EXPECT_LT(last, 1e-3 * first);
}

TEST(WindowTrainer, NonFiniteTargetLeavesWeightsUnchanged) {
  auto samples = sine_samples(4);
  samples[2].target = std::nan("");
  Tiny net;
  net.initialize(5);
  const Tiny::Params before = net.params();
  WindowTrainer<Tiny, 4> t;
  const auto r = t.iterate(net, samples.data(), 4, LmConfig{});
  EXPECT_EQ(r.outcome, LmOutcome::kNonFinite);
  EXPECT_EQ(net.params(), before);
}

TEST(WindowTrainer, GivesUpWithinTheTrialBoundAndRestoresWeights) {
  // A zero-residual window: no step can lower the error, every trial is rejected.
  auto samples = sine_samples(4);
  Tiny net;
  net.initialize(5);
  for (auto& s : samples) s.target = net.forward(s.x);
  const Tiny::Params before = net.params();
  WindowTrainer<Tiny, 4> t;
  LmConfig cfg;
  cfg.max_trials = 3;
  const auto r = t.iterate(net, samples.data(), 4, cfg);
  EXPECT_EQ(r.outcome, LmOutcome::kNoImprovement);
  EXPECT_EQ(r.trials, 3);
  EXPECT_EQ(net.params(), before);
}

TEST(WindowTrainer, ReportsMuLimit) {
  auto samples = sine_samples(4);
  Tiny net;
  net.initialize(5);
  for (auto& s : samples) s.target = net.forward(s.x);
  WindowTrainer<Tiny, 4> t;
  LmConfig cfg;
  cfg.max_trials = 100;
  cfg.mu_max = 1.0;  // 1e-3 * 10^4 > 1: the fourth increase passes the limit
  const auto r = t.iterate(net, samples.data(), 4, cfg);
  EXPECT_EQ(r.outcome, LmOutcome::kMuLimit);
  EXPECT_EQ(r.trials, 4);
}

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

namespace {

// The trainers are scalar-generic: a single-precision network (for an FPU without double)
// trains the same way.
TEST(WindowTrainer, SinglePrecisionNetworkTrains) {
  using F = windhover::nn::Mlp<float, 1, 3>;
  std::vector<Sample<float, 1>> s(4);
  for (int i = 0; i < 4; ++i) {
    s[static_cast<std::size_t>(i)].x << -0.75f + 0.5f * static_cast<float>(i);
    s[static_cast<std::size_t>(i)].target = 0.5f * s[static_cast<std::size_t>(i)].x(0);
  }
  F net;
  net.initialize(2);
  WindowTrainer<F, 4> t;
  float first = 0.0f, last = 0.0f;
  for (int k = 0; k < 10; ++k) {
    const auto r = t.iterate(net, s.data(), 4, LmConfig{});
    if (k == 0) first = r.sse_before;
    last = r.sse_after;
  }
  EXPECT_LT(last, 1e-3f * first);
}

}  // namespace
