// Issue 4: "A flight can also start from pre-trained weights that a host tool produced from a
// recorded flight." Record a neuro flight, train on it as windhover-train does, write and read
// the weights file, fly again from it: finite commands throughout, the estimators ready from
// the first tick (no 2 s of nominal values, no offline training), and the tracking error
// beside the cold start's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <ostream>

#include "firmware/app/flight_task.hpp"
#include "tests/tools/temp_path.hpp"
#include "tools/lib/io/csv_log.hpp"
#include "tools/lib/io/weights_file.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"
#include "tools/lib/train/training_set.hpp"

namespace windhover::tools {
namespace {

// Every command the flight task sends, and the estimates behind it, must be finite.
class FiniteCheck final : public RunObserver {
 public:
  void on_tick(const TickRecord& r) override {
    if (r.fc == nullptr) return;
    ++ticks;
    bool ok = std::isfinite(r.fc->estimates.mass_kg) && std::isfinite(r.fc->estimates.dist_x_mps2) &&
              std::isfinite(r.fc->estimates.dist_y_mps2);
    for (double u : r.fc->u) ok = ok && std::isfinite(u);
    for (double w : r.fc->omega_radps) ok = ok && std::isfinite(w);
    if (!ok) ++non_finite;
    if (r.tick == 1) first_estimates = r.fc->estimates;
  }
  std::uint64_t ticks = 0;
  std::uint64_t non_finite = 0;
  estimation::Estimates first_estimates{};
};

struct Case {
  const char* name;
  sitl::PayloadProfile payload;
  sitl::WindProfile wind;
};

// Names the case in test listings instead of a byte dump.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class WarmStart : public ::testing::TestWithParam<Case> {};

TEST_P(WarmStart, FromWeightsTrainedOnARecordedFlight) {
  Scenario sc;
  sc.trajectory = trajectory::Kind::kHelicalLemniscate;
  sc.estimator = estimation::Mode::kNeuro;
  sc.payload = GetParam().payload;
  sc.wind = GetParam().wind;

  // 1. Record a cold-start neuro flight.
  const auto csv_path = test::temp_path(std::string(GetParam().name) + "_recorded.csv");
  RunResult cold;
  {
    CsvLog log(csv_path.string());
    ASSERT_TRUE(log.ok());
    cold = run_scenario(sc, &log);
    ASSERT_TRUE(log.close());
  }

  // 2. Train on it and write the weights file, as windhover-train does.
  RecordedFlight flight;
  std::string error;
  ASSERT_TRUE(read_flight_csv(csv_path.string(), flight, error)) << error;
  std::filesystem::remove(csv_path);
  TrainingSet set;
  add_flight(flight, default_bank_config(), set);
  nn::LmConfig lm{};
  lm.max_epochs = 200;
  EstimatorWeights trained;
  EstimatorNet net;
  NetParams* out[3] = {&trained.mass, &trained.dist_x, &trained.dist_y};
  const std::vector<NetSample>* data[3] = {&set.mass.samples, &set.dist_x.samples, &set.dist_y.samples};
  for (std::size_t i = 0; i < 3; ++i) {
    const TrainResult r = train_network(net, *data[i], 1 + i, lm);
    ASSERT_TRUE(r.finite);
    ASSERT_LT(r.sse_final, r.sse_initial);
    *out[i] = net.params();
  }
  const auto weights_path = test::temp_path(std::string(GetParam().name) + "_weights.json");
  ASSERT_TRUE(write_weights_file(weights_path.string(), trained, error)) << error;
  EstimatorWeights loaded;
  ASSERT_TRUE(read_weights_file(weights_path.string(), loaded, error)) << error;
  std::filesystem::remove(weights_path);

  // 3. Fly the same scenario from the file.
  const auto warm_flight = std::make_unique<LockstepFlight>(sc);
  estimation::EstimatorBank& bank = warm_flight->task().estimator().bank();
  ASSERT_TRUE(apply_weights(loaded, bank, error)) << error;
  FiniteCheck check;
  const RunResult warm = warm_flight->run(&check);

  EXPECT_EQ(check.ticks, 1500u);
  EXPECT_EQ(check.non_finite, 0u);
  EXPECT_EQ(warm.fc.clipped_commands, 0u);
  const estimation::BankCounters c = bank.snapshot_counters();
  for (const estimation::EstimatorCounters* e : {&c.mass, &c.dist_x, &c.dist_y}) {
    // Every tick with period data got the network's estimate (tick 0 has none: held).
    EXPECT_EQ(e->nominal_ticks, 0u);
    EXPECT_EQ(e->offline_trainings, 0u);
    EXPECT_GT(e->online_steps, 1400u);
  }
  EXPECT_EQ(c.held_ticks, 1u);
  // From tick 1 on the estimate is the network's, not the nominal mass.
  EXPECT_NE(check.first_estimates.mass_kg, 0.52);
  EXPECT_TRUE(bank.mass().ready() && bank.dist_x().ready() && bank.dist_y().ready());

  std::printf("%s: MSE_T cold %.4f m, warm %.4f m; MAX_T cold %.4f m, warm %.4f m; "
              "warm resets mass %u/%u/%u\n",
              GetParam().name, cold.metrics.mse_t, warm.metrics.mse_t, cold.metrics.max_t,
              warm.metrics.max_t,
              c.mass.resets_divergence + c.mass.resets_mu_limit + c.mass.resets_non_finite,
              c.dist_x.resets_divergence + c.dist_x.resets_mu_limit + c.dist_x.resets_non_finite,
              c.dist_y.resets_divergence + c.dist_y.resets_mu_limit + c.dist_y.resets_non_finite);
  RecordProperty("mse_t_cold_m", std::to_string(cold.metrics.mse_t));
  RecordProperty("mse_t_warm_m", std::to_string(warm.metrics.mse_t));
  // Not a claim that warm beats cold (it does not always: README, "Pre-trained estimator weights"): a sanity bound
  // that the warm start flies the trajectory at all.
  EXPECT_LT(warm.metrics.mse_t, 1.0);
}

INSTANTIATE_TEST_SUITE_P(
    PayloadAndWind, WarmStart,
    ::testing::Values(Case{"payload_step", sitl::PayloadProfile::kStep, sitl::WindProfile::kNone},
                      Case{"payload_sine", sitl::PayloadProfile::kSine, sitl::WindProfile::kNone},
                      Case{"wind_step", sitl::PayloadProfile::kNone, sitl::WindProfile::kStep}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace windhover::tools
