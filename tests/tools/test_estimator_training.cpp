// The estimators' JSON says whether each network trained and, if not, why
// (tools/lib/runner/summary.cpp: untrained_reason, estimators_json).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tools/lib/runner/summary.hpp"

using namespace windhover;
using estimation::EstimatorPhase;

namespace {

estimation::TrainingStatus status(EstimatorPhase phase, int samples, int ticks) {
  estimation::TrainingStatus t;
  t.phase = phase;
  t.data_samples = samples;
  t.min_samples = 20;
  t.collected_ticks = ticks;
  t.collect_ticks = 200;
  return t;
}

}  // namespace

TEST(EstimatorTraining, EachReasonANetworkNeverTrained) {
  const estimation::EstimatorCounters none{};
  EXPECT_EQ(tools::untrained_reason(none, status(EstimatorPhase::kCollect, 12, 200)),
            "too few samples (12 of 20)");
  EXPECT_EQ(tools::untrained_reason(none, status(EstimatorPhase::kCollect, 90, 149)),
            "collection not finished (149 of 200 ticks)");
  EXPECT_EQ(tools::untrained_reason(none, status(EstimatorPhase::kAwaitBatch, 200, 0)),
            "offline training waiting for the shared trainer");
  EXPECT_EQ(tools::untrained_reason(none, status(EstimatorPhase::kBatch, 200, 0)),
            "offline training not finished");
}

TEST(EstimatorTraining, TrainedOnceOrFromWeightsIsNoReason) {
  estimation::EstimatorCounters once{};
  once.offline_trainings = 1;
  // Trained, then reset and collecting again: it did train.
  EXPECT_EQ(tools::untrained_reason(once, status(EstimatorPhase::kCollect, 3, 10)), "");
  estimation::TrainingStatus loaded = status(EstimatorPhase::kOnline, 0, 0);
  loaded.from_weights = true;
  EXPECT_EQ(tools::untrained_reason(estimation::EstimatorCounters{}, loaded), "");
}

TEST(EstimatorTraining, JsonKeepsItsKeysAndAddsTrainedReasonReady) {
  estimation::BankCounters b{};
  b.mass.samples = 231;
  b.mass.offline_trainings = 1;
  b.mass_training = status(EstimatorPhase::kOnline, 200, 0);
  b.dist_x_training = status(EstimatorPhase::kBatch, 200, 0);
  b.dist_y_training = status(EstimatorPhase::kCollect, 5, 200);
  const nlohmann::json j = tools::estimators_json(b);
  EXPECT_EQ(j["mass"]["samples"], 231);
  EXPECT_EQ(j["mass"]["offline_trainings"], 1);
  EXPECT_TRUE(j["mass"].contains("resets_mu_limit"));
  EXPECT_TRUE(j.contains("batch_units"));
  EXPECT_TRUE(j.contains("held_ticks"));
  EXPECT_EQ(j["mass"]["trained"], true);
  EXPECT_TRUE(j["mass"]["reason"].is_null());
  EXPECT_EQ(j["mass"]["ready"], true);
  EXPECT_EQ(j["dist_x"]["trained"], false);
  EXPECT_EQ(j["dist_x"]["reason"], "offline training not finished");
  EXPECT_EQ(j["dist_x"]["ready"], false);
  EXPECT_EQ(j["dist_y"]["reason"], "too few samples (5 of 20)");
}
