// Levenberg-Marquardt window trainer, its two step forms: the N x N and P x P forms give the same
// step; non-finite data, the trial bound and the mu limit leave or restore the weights. (Fitting
// a window and the single-precision network: test_lm_window_fit.cpp; the batch trainer:
// test_lm_batch.cpp. Each file instantiates its own trainers, so the three compile in parallel.)
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/firmware/nn/lm_test_samples.hpp"

namespace {

using windhover::nn::LmConfig;
using windhover::nn::LmOutcome;
using windhover::nn::Sample;
using windhover::nn::WindowTrainer;
using windhover::nn::test::sine_samples;
using windhover::nn::test::Tiny;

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

}  // namespace
