// One neural estimator and the bank: the schedule of Pseudocode 1 (nominal until trained,
// offline training in bounded work, then online learning) and the protection layer (bounds,
// rate limit, resets on non-finite output and on divergence), each counted.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/estimation/estimator_bank.hpp"
#include "firmware/estimation/neural_estimator.hpp"

namespace {

using namespace windhover::estimation;
using Est = NeuralEstimator<2, 6, 4, 50>;
using Trainer = windhover::nn::WindowTrainer<Est::Net, 4>;
using Batch = windhover::nn::BatchTrainer<Est::Net, 10>;

NeuralEstimatorConfig<2> config() {
  NeuralEstimatorConfig<2> c;
  c.input_range = {windhover::nn::Range{-1, 1}, windhover::nn::Range{-1, 1}};
  c.target_range = {0.0, 4.0};
  c.nominal = 1.0;
  c.lo = 0.5;
  c.hi = 3.5;
  c.max_step = 0.25;
  c.collect_ticks = 30;
  c.min_samples = 10;
  c.diverge_ticks = 20;
  return c;
}

Target valid(double v) { return {v, TargetStatus::kValid}; }

/// Runs the estimator on a constant-target signal until it is online; returns the tick.
std::uint32_t bring_online(Est& e, Trainer& t, Batch& b, double target) {
  std::uint32_t k = 0;
  for (; k < 1000 && !e.ready(); ++k) {
    const double x = std::sin(0.1 * k);
    (void)e.estimate({x, 0.5 * x}, k);
    e.learn(valid(target), t);
    if (e.awaiting_batch()) e.start_batch(b);
    if (e.phase() == EstimatorPhase::kBatch && b.work(3)) e.finish_batch(true);
  }
  return k;
}

TEST(NeuralEstimator, NominalUntilTrainedThenLearnsTheTarget) {
  Est e;
  e.configure(config());
  Trainer t;
  Batch b;
  for (std::uint32_t k = 0; k < 29; ++k) {
    EXPECT_DOUBLE_EQ(e.estimate({0.1, 0.2}, k), 1.0);
    e.learn(valid(2.0), t);
    EXPECT_EQ(e.phase(), EstimatorPhase::kCollect);
  }
  const std::uint32_t ready_at = bring_online(e, t, b, 2.0);
  EXPECT_TRUE(e.ready());
  EXPECT_LT(ready_at, 200u);
  EXPECT_EQ(e.counters().offline_trainings, 1u);
  double est = 0;
  for (std::uint32_t k = ready_at; k < ready_at + 40; ++k) {
    est = e.estimate({std::sin(0.1 * k), 0.5 * std::sin(0.1 * k)}, k);
    e.learn(valid(2.0), t);
  }
  EXPECT_NEAR(est, 2.0, 0.02);
  EXPECT_GT(e.counters().online_steps, 30u);
}

TEST(NeuralEstimator, DropsAndCountsInvalidTargets) {
  Est e;
  e.configure(config());
  Trainer t;
  (void)e.estimate({0, 0}, 0);
  e.learn({0.0, TargetStatus::kSingular}, t);
  e.learn({9.0, TargetStatus::kImplausible}, t);
  e.learn({0.0, TargetStatus::kNonFinite}, t);
  EXPECT_EQ(e.counters().singular, 1u);
  EXPECT_EQ(e.counters().implausible, 1u);
  EXPECT_EQ(e.counters().non_finite_targets, 1u);
  EXPECT_EQ(e.counters().samples, 0u);
}

TEST(NeuralEstimator, EstimateIsRateLimitedAndBounded) {
  Est e;
  e.configure(config());
  Trainer t;
  Batch b;
  const std::uint32_t k0 = bring_online(e, t, b, 1.0);
  // Teach a target far above the bound: the estimate climbs by at most max_step a tick and
  // stops at hi.
  double prev = e.estimate({0.0, 0.0}, k0);
  for (std::uint32_t k = k0 + 1; k < k0 + 60; ++k) {
    e.learn(valid(3.9), t);
    const double est = e.estimate({0.0, 0.0}, k);
    EXPECT_LE(est - prev, 0.25 + 1e-12);
    EXPECT_LE(est, 3.5);
    prev = est;
  }
  EXPECT_DOUBLE_EQ(prev, 3.5);
  EXPECT_GT(e.counters().rate_limited, 0u);
  EXPECT_GT(e.counters().clamped, 0u);
}

TEST(NeuralEstimator, NonFiniteOutputResetsToNominal) {
  Est e;
  e.configure(config());
  Trainer t;
  Batch b;
  const std::uint32_t k0 = bring_online(e, t, b, 2.0);
  ASSERT_TRUE(e.ready());
  EXPECT_DOUBLE_EQ(e.estimate({std::nan(""), 0.0}, k0), 1.0);
  EXPECT_EQ(e.counters().resets_non_finite, 1u);
  EXPECT_EQ(e.phase(), EstimatorPhase::kCollect);
  // It collects and trains again from scratch.
  bring_online(e, t, b, 2.0);
  EXPECT_TRUE(e.ready());
  EXPECT_EQ(e.counters().offline_trainings, 2u);
}

TEST(NeuralEstimator, PersistentWindowErrorCountsAsDivergenceAndResets) {
  Est e;
  e.configure(config());
  Trainer t;
  Batch b;
  std::uint32_t k = bring_online(e, t, b, 2.0);
  // Contradictory targets for the same input: no network can fit the window, its RMS error
  // stays near 1 (normalised), above diverge_rms = 0.5.
  for (int i = 0; i < 25 && e.ready(); ++i, ++k) {
    (void)e.estimate({0.3, 0.3}, k);
    e.learn(valid(i % 2 == 0 ? 0.0 : 4.0), t);
  }
  EXPECT_EQ(e.counters().resets_divergence, 1u);
  EXPECT_FALSE(e.ready());
  EXPECT_DOUBLE_EQ(e.estimate({0.3, 0.3}, k), 1.0);
}

TEST(NeuralEstimator, RejectsNonFiniteWeights) {
  Est e;
  e.configure(config());
  Est::Net::Params w = Est::Net::Params::Zero();
  w(3) = INFINITY;
  EXPECT_FALSE(e.load_weights(w));
  EXPECT_FALSE(e.ready());
  w(3) = 0.0;
  EXPECT_TRUE(e.load_weights(w));
  EXPECT_TRUE(e.ready());
}

/// Data of a hover-like period for true mass m (no wind).
PeriodData hover(double m, double t) {
  PeriodData p;
  p.roll_start_rad = p.roll_end_rad = 0.02 * std::sin(3 * t);
  p.pitch_start_rad = p.pitch_end_rad = 0.02 * std::cos(2 * t);
  p.u1_rad2ps2 = (m * 9.81 + 0.3 * std::sin(5 * t)) / 3.13e-5;
  p.mass_est_kg = 0.52;
  const double f = 3.13e-5 * p.u1_rad2ps2 / m;
  p.acc_mps2[0] = -std::sin(p.pitch_start_rad) * std::cos(p.roll_start_rad) * f;
  p.acc_mps2[1] = std::sin(p.roll_start_rad) * f;
  p.acc_mps2[2] = -9.81 + std::cos(p.pitch_start_rad) * std::cos(p.roll_start_rad) * f;
  return p;
}

TEST(EstimatorBank, FollowsPseudocode1AndTracksAMassStep) {
  EstimatorBank bank;
  BankEstimates e;
  std::uint32_t mass_ready_tick = 0;
  for (std::uint32_t k = 0; k < 800; ++k) {
    const double t = 0.01 * k;
    PeriodData p = hover(t < 4.0 ? 0.52 : 1.56, t);
    p.mass_est_kg = e.mass_kg > 0 ? e.mass_kg : 0.52;
    e = bank.step(p);
    if (k < 199) {
      // The first 2 s: collecting, the controller gets the nominal values.
      ASSERT_FALSE(e.mass_ready) << k;
      ASSERT_DOUBLE_EQ(e.mass_kg, 0.52);
      ASSERT_DOUBLE_EQ(e.dist_x_mps2, 0.0);
    }
    if (e.mass_ready && mass_ready_tick == 0) mass_ready_tick = k;
    if (k == 399) {
      EXPECT_NEAR(e.mass_kg, 0.52, 0.02);
    }
  }
  EXPECT_GT(mass_ready_tick, 199u);
  EXPECT_LT(mass_ready_tick, 300u);
  EXPECT_TRUE(e.dist_x_ready && e.dist_y_ready);
  EXPECT_NEAR(e.mass_kg, 1.56, 0.05);
  const BankCounters c = bank.snapshot_counters();
  EXPECT_EQ(c.mass.offline_trainings, 1u);
  EXPECT_EQ(c.dist_x.offline_trainings, 1u);
  EXPECT_EQ(c.dist_y.offline_trainings, 1u);
  EXPECT_EQ(c.mass.resets_non_finite + c.mass.resets_divergence + c.mass.resets_mu_limit, 0u);
}

TEST(EstimatorBank, HoldsItsEstimatesWithoutPeriodData) {
  EstimatorBank bank;
  const BankEstimates h = bank.hold();
  EXPECT_DOUBLE_EQ(h.mass_kg, 0.52);
  EXPECT_EQ(bank.counters().held_ticks, 1u);
}

}  // namespace

// Frame loss: a sample every fourth tick only. The collection still lasts 2 s of flight and the
// offline training goes on during the ticks without a sample, so all three networks train.
TEST(EstimatorBank, TrainsWhenSamplesAreScarce) {
  const auto fly = [](bool offline_on_hold, std::uint32_t& mass_ready_tick) {
    EstimatorBank bank;
    BankEstimates e;
    mass_ready_tick = 0;
    for (std::uint32_t k = 0; k < 800; ++k) {
      if (k % 4 == 1) {
        PeriodData p = hover(k < 400 ? 0.52 : 1.56, 0.01 * k);
        p.mass_est_kg = e.mass_kg > 0 ? e.mass_kg : 0.52;
        e = bank.estimate(p);
        bank.learn();
      } else {
        e = bank.hold();
        bank.learn(offline_on_hold);
      }
      if (e.mass_ready && mass_ready_tick == 0) mass_ready_tick = k;
      if (k == 150) {
        const TrainingStatus t = bank.snapshot_counters().mass_training;
        EXPECT_EQ(t.phase, EstimatorPhase::kCollect);
        EXPECT_EQ(t.data_samples, 38);  // ticks 1, 5, ..., 149
        EXPECT_EQ(t.collected_ticks, 149);  // ticks 1..149: the first sample starts the clock
        EXPECT_EQ(t.collect_ticks, 200);
      }
    }
    return bank.snapshot_counters();
  };
  std::uint32_t ready = 0;
  const BankCounters c = fly(true, ready);
  EXPECT_EQ(c.mass.samples, 200u);
  EXPECT_EQ(c.mass.offline_trainings, 1u);
  EXPECT_EQ(c.dist_x.offline_trainings, 1u);
  EXPECT_EQ(c.dist_y.offline_trainings, 1u);
  EXPECT_GT(ready, 200u);  // the collection ended at 2 s of flight, with 50 samples
  EXPECT_LT(ready, 300u);
  EXPECT_EQ(c.dist_y_training.phase, EstimatorPhase::kOnline);
  // Without offline units on held ticks (the failsafe's shed learning) the training gets only
  // the sample ticks' units, so it ends later.
  std::uint32_t ready_shed = 0;
  (void)fly(false, ready_shed);
  EXPECT_GT(ready_shed, ready);
}
