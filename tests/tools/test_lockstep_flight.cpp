// LockstepFlight (run_scenario's flight, with its task reachable before and after the run):
// it flies once and leaves the task readable.
#include "tools/lib/runner/lockstep_flight.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "firmware/app/flight_task.hpp"

namespace windhover::tools {
namespace {

TEST(LockstepFlight, FliesOnceAndTheTaskStaysReadable) {
  Scenario sc;
  sc.estimator = estimation::Mode::kNeuro;
  sc.duration_s = 3.0;
  const auto f = std::make_unique<LockstepFlight>(sc);
  EXPECT_FALSE(f->ran());
  const RunResult first = f->run();
  EXPECT_TRUE(f->ran());
  EXPECT_EQ(first.ticks, 301u);
  EXPECT_EQ(f->task().counters().snapshots, 300u);
  // After 2 s of data and the offline training the mass network is online.
  EXPECT_TRUE(f->task().estimator().bank().mass().ready());
  const RunResult again = f->run();
  EXPECT_EQ(again.metrics.mse_t, first.metrics.mse_t);
  EXPECT_EQ(f->task().counters().snapshots, 300u);  // no second flight
}

}  // namespace
}  // namespace windhover::tools
