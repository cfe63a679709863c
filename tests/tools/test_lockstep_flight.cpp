// LockstepFlight repeats run_scenario's tick sequence so that windhover-sim can reach the flight
// task; the two must fly the same flight bit for bit.
#include "tools/train/lockstep_flight.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "tests/tools/temp_path.hpp"
#include "tools/common/csv_log.hpp"
#include "tools/common/trace_writer.hpp"

namespace windhover::tools {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Logs {
  RunResult result;
  std::string csv;
  std::string trace;
};

template <typename Fly>
Logs fly_logged(const std::string& tag, Fly fly) {
  const auto csv_path = test::temp_path(tag + ".csv");
  const auto trace_path = test::temp_path(tag + ".log");
  Logs out;
  {
    CsvLog csv(csv_path.string());
    TraceWriter trace(trace_path.string(), "vcan0");
    EXPECT_TRUE(csv.ok() && trace.ok());
    out.result = fly(&csv, &trace);
    EXPECT_TRUE(csv.close());
    EXPECT_TRUE(trace.close());
  }
  out.csv = slurp(csv_path);
  out.trace = slurp(trace_path);
  std::filesystem::remove(csv_path);
  std::filesystem::remove(trace_path);
  return out;
}

TEST(LockstepFlight, WithoutHooksItFliesExactlyWhatRunScenarioFlies) {
  Scenario sc;
  sc.estimator = estimation::Mode::kNeuro;  // the mode --weights is for: learning included
  sc.payload = sitl::PayloadProfile::kStep;
  sc.wind = sitl::WindProfile::kStep;
  sc.duration_s = 5.0;
  const Logs a = fly_logged("runner", [&](RunObserver* o, hal::BusObserver* b) { return run_scenario(sc, o, b); });
  const Logs b = fly_logged("lockstep", [&](RunObserver* o, hal::BusObserver* bo) {
    const auto f = std::make_unique<LockstepFlight>(sc);
    return f->run(o, bo);
  });
  ASSERT_GT(a.csv.size(), 100000u);
  EXPECT_EQ(a.csv, b.csv);
  EXPECT_EQ(a.trace, b.trace);
  EXPECT_EQ(a.result.metrics.mse_t, b.result.metrics.mse_t);
  EXPECT_EQ(a.result.metrics.max_t, b.result.metrics.max_t);
  EXPECT_EQ(a.result.metrics.samples, b.result.metrics.samples);
  EXPECT_EQ(a.result.ticks, b.result.ticks);
  EXPECT_EQ(a.result.bus_frames, b.result.bus_frames);
  EXPECT_EQ(a.result.esc_timeouts, b.result.esc_timeouts);
  EXPECT_EQ(a.result.fc.snapshots, b.result.fc.snapshots);
  EXPECT_EQ(a.result.fc.saturated_rotors, b.result.fc.saturated_rotors);
  EXPECT_EQ(a.result.plant.commands, b.result.plant.commands);
  EXPECT_EQ(a.result.estimator_resets, b.result.estimator_resets);
  const estimation::BankCounters& ea = a.result.estimators;
  const estimation::BankCounters& eb = b.result.estimators;
  EXPECT_EQ(ea.batch_units, eb.batch_units);
  EXPECT_EQ(ea.held_ticks, eb.held_ticks);
  EXPECT_GT(ea.mass.online_steps, 0u);  // the comparison covers online learning
  EXPECT_EQ(ea.mass.online_steps, eb.mass.online_steps);
  EXPECT_EQ(ea.mass.online_improved, eb.mass.online_improved);
  EXPECT_EQ(ea.dist_x.online_improved, eb.dist_x.online_improved);
  EXPECT_EQ(ea.dist_y.online_improved, eb.dist_y.online_improved);
  EXPECT_EQ(ea.mass.samples, eb.mass.samples);
}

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
