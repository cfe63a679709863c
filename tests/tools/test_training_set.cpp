// The training data windhover-train rebuilds from a recorded flight against the firmware's own
// estimator bank: same periods, same tapped delay lines, same normalisation.
#include "tools/lib/train/training_set.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "firmware/can/esc_scaling.hpp"
#include "firmware/control/mixer.hpp"
#include "tests/tools/temp_path.hpp"
#include "tools/lib/io/csv_log.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"
#include "tools/lib/io/weights_file.hpp"

namespace windhover::tools {
namespace {

// One recorded neuro flight with both disturbances, shared by the tests of this file.
class RecordedNeuroFlight : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Scenario sc;
    sc.estimator = estimation::Mode::kNeuro;
    sc.payload = sitl::PayloadProfile::kStep;
    sc.wind = sitl::WindProfile::kStep;
    sc.duration_s = 6.0;
    // The bank's own estimates are what the CSV records (no bootstrap blended into them), so
    // that the firmware bank replayed below must reproduce them.
    sc.estimator_settings.bootstrap = estimation::Bootstrap::kNone;
    const auto path = test::temp_path("training_flight.csv");
    {
      CsvLog log(path.string());
      ASSERT_TRUE(log.ok());
      run_scenario(sc, &log);
      ASSERT_TRUE(log.close());
    }
    flight_ = std::make_unique<RecordedFlight>();
    std::string error;
    ASSERT_TRUE(read_flight_csv(path.string(), *flight_, error)) << error;
    std::filesystem::remove(path);
  }
  static void TearDownTestSuite() { flight_.reset(); }
  static std::unique_ptr<RecordedFlight> flight_;
};
std::unique_ptr<RecordedFlight> RecordedNeuroFlight::flight_;

TEST_F(RecordedNeuroFlight, PeriodsAreRebuiltFromConsecutiveRows) {
  const FlightPeriods fp = periods_of(*flight_);
  // 601 rows: periods 0..599, the last row only ends one.
  ASSERT_EQ(fp.periods.size(), flight_->rows.size() - 1);
  EXPECT_EQ(fp.skipped, 0u);
  EXPECT_TRUE(fp.new_segment.front());
  EXPECT_EQ(std::count(fp.new_segment.begin(), fp.new_segment.end(), true), 1);
  const RecordedPeriod& p = fp.periods[300];
  const FlightRow& a = flight_->rows[300];
  const FlightRow& b = flight_->rows[301];
  EXPECT_DOUBLE_EQ(p.data.acc_mps2[2], (b.vel_mps[2] - a.vel_mps[2]) / control::kTs_s);
  EXPECT_EQ(p.data.roll_start_rad, a.roll_rad);
  EXPECT_EQ(p.data.pitch_end_rad, b.pitch_rad);
  EXPECT_EQ(p.data.mass_est_kg, a.mass_est_kg);
  control::RotorSpeeds sent{};
  for (std::size_t i = 0; i < 4; ++i) sent[i] = can::cmd_to_rotor_speed(a.esc_cmd[i], 1000.0);
  EXPECT_EQ(p.data.u1_rad2ps2, control::control_from_rotor_speeds(sent)[0]);
  // The priming tick commands zero speeds: no thrust, so its mass target is singular.
  EXPECT_EQ(fp.periods[0].data.u1_rad2ps2, 0.0);
}

TEST_F(RecordedNeuroFlight, RowsWithoutCommandAndTimeGapsAreSkipped) {
  RecordedFlight f = *flight_;
  f.rows.resize(20);
  f.rows[5].commanded = false;  // a tick without a command: period 5 is missing
  for (std::size_t k = 12; k < f.rows.size(); ++k) f.rows[k].t_s += 1.0;  // rows 11 -> 12: gap
  const FlightPeriods fp = periods_of(f);
  EXPECT_EQ(fp.skipped, 2u);  // period 5 and the gap 11 -> 12
  ASSERT_EQ(fp.periods.size(), 17u);  // rows 0..18 start periods, row 19 only ends one
  // Delay lines restart after the gap only: the bank holds them over a missed period.
  for (std::size_t i = 0; i < fp.periods.size(); ++i) {
    EXPECT_EQ(fp.new_segment[i], fp.periods[i].row == 0 || fp.periods[i].row == 12) << i;
  }
}

// The rebuilt periods, fed to a fresh EstimatorBank in flight order, reproduce the estimates the
// flight's own bank gave the controller. An off-by-one in the period timing, a wrong u1 or a
// wrong mass estimate would make the replay part from the recording at once. What remains is
// the sensor frames' quantisation (1e-4 m/s^2, 1e-6 rad), which the flight's bank saw and the
// CSV does not: through 5 s (collection, offline training, payload and wind steps) it moves
// the mass estimate by under 1 g and the wind estimates by under 0.005 m/s^2; later, under payload and gusts together,
// an LM step accepted in one run and refused in the other lets the mass estimates part by up
// to about 0.1 kg for some ticks, so the whole flight is held to a mean.
TEST_F(RecordedNeuroFlight, ReplayedThroughTheFirmwareBankTheyReproduceTheRecordedEstimates) {
  const FlightPeriods fp = periods_of(*flight_);
  auto bank = std::make_unique<estimation::EstimatorBank>(default_bank_config());
  double max_mass_err_5s_kg = 0.0;
  double max_dist_err_mps2 = 0.0;
  double sum_mass_err_kg = 0.0;
  std::size_t compared = 0;
  for (const RecordedPeriod& p : fp.periods) {
    const std::size_t k = p.row + 1;  // the tick that learns period p.row
    if (k + 1 >= flight_->rows.size()) break;  // the last row has no estimates
    const estimation::BankEstimates e = bank->step(p.data);
    const FlightRow& rec = flight_->rows[k];
    const double mass_err = std::fabs(e.mass_kg - rec.mass_est_kg);
    if (rec.t_s <= 5.0) max_mass_err_5s_kg = std::max(max_mass_err_5s_kg, mass_err);
    sum_mass_err_kg += mass_err;
    max_dist_err_mps2 = std::max({max_dist_err_mps2, std::fabs(e.dist_x_mps2 - rec.dist_x_est_mps2),
                                  std::fabs(e.dist_y_mps2 - rec.dist_y_est_mps2)});
    ++compared;
  }
  const double mean_mass_err_kg = sum_mass_err_kg / static_cast<double>(compared);
  std::printf("replay of %zu ticks: mass max |diff| %.3g kg through 5 s, mean %.3g kg; "
              "wind max |diff| %.3g m/s^2\n",
              compared, max_mass_err_5s_kg, mean_mass_err_kg, max_dist_err_mps2);
  EXPECT_EQ(compared, 599u);
  EXPECT_TRUE(bank->mass().ready() && bank->dist_x().ready() && bank->dist_y().ready());
  EXPECT_LT(max_mass_err_5s_kg, 2e-3);
  EXPECT_LT(mean_mass_err_kg, 1e-2);
  EXPECT_LT(max_dist_err_mps2, 2e-2);
}

// Weights trained on the rebuilt samples, loaded into a firmware bank: at every tick where the
// bank's protection layer does not intervene, the bank's estimate equals the host network's
// prediction for the host-built inputs. That pins the inputs, their order, the delay lines and
// both normalisations to the firmware's.
TEST_F(RecordedNeuroFlight, HostInputsAndNormalisationEqualTheBanks) {
  const estimation::BankConfig cfg = default_bank_config();
  TrainingSet set;
  add_flight(*flight_, cfg, set);
  EstimatorWeights w;
  EstimatorNet net;
  const nn::LmConfig lm{};
  ASSERT_TRUE(train_network(net, set.mass.samples, 1, lm).finite);
  w.mass = net.params();
  ASSERT_TRUE(train_network(net, set.dist_x.samples, 2, lm).finite);
  w.dist_x = net.params();
  ASSERT_TRUE(train_network(net, set.dist_y.samples, 3, lm).finite);
  w.dist_y = net.params();

  auto bank = std::make_unique<estimation::EstimatorBank>(cfg);
  std::string error;
  ASSERT_TRUE(apply_weights(w, *bank, error)) << error;
  InputBuilder inputs(cfg);
  const BankNormalisation& norm = inputs.normalisation();
  const FlightPeriods fp = periods_of(*flight_);
  EstimatorNet host;
  // Bounds and rate limits of the bank (BankConfig): where they act the outputs differ by design.
  const auto free = [](double raw, double prev, double lo, double hi, double step) {
    return raw > lo && raw < hi && std::fabs(raw - prev) < step;
  };
  double prev[3] = {cfg.nominal_mass_kg(), 0.0, 0.0};
  std::size_t compared[3] = {0, 0, 0};
  for (const RecordedPeriod& p : fp.periods) {
    const InputBuilder::Inputs in = inputs.push(p.data);
    // The bank learns online after each estimate, so predict with its weights of this tick.
    const EstimatorNet* nets[3] = {&bank->mass().net(), &bank->dist_x().net(), &bank->dist_y().net()};
    const EstimatorNet::Input* xs[3] = {&in.mass, &in.dist_x, &in.dist_y};
    const nn::Range* ranges[3] = {&norm.mass.target, &norm.dist.target, &norm.dist.target};
    double raw[3];
    for (int i = 0; i < 3; ++i) {
      host.params() = nets[i]->params();
      raw[i] = ranges[i]->from_unit(host.forward(*xs[i]));
    }
    const estimation::BankEstimates e = bank->step(p.data);
    ASSERT_TRUE(e.mass_ready && e.dist_x_ready && e.dist_y_ready);
    const double got[3] = {e.mass_kg, e.dist_x_mps2, e.dist_y_mps2};
    const double lo[3] = {cfg.mass_min_kg(), -cfg.dist_max_mps2, -cfg.dist_max_mps2};
    const double hi[3] = {cfg.mass_max_kg(), cfg.dist_max_mps2, cfg.dist_max_mps2};
    const double step[3] = {cfg.mass_step_kg(), cfg.dist_step_mps2, cfg.dist_step_mps2};
    for (int i = 0; i < 3; ++i) {
      if (free(raw[i], prev[i], lo[i], hi[i], step[i])) {
        EXPECT_NEAR(got[i], raw[i], 1e-12) << "network " << i << " period " << p.row;
        ++compared[i];
      }
      prev[i] = got[i];
    }
  }
  for (int i = 0; i < 3; ++i) EXPECT_GT(compared[i], 500u) << "network " << i;
}

TEST_F(RecordedNeuroFlight, DroppedTargetsAreCountedByCause) {
  TrainingSet set;
  add_flight(*flight_, default_bank_config(), set);
  EXPECT_EQ(set.periods, 600u);
  for (const NetData* d : {&set.mass, &set.dist_x, &set.dist_y}) {
    EXPECT_EQ(d->samples.size() + d->dropped.total(), set.periods);
  }
  EXPECT_GE(set.mass.dropped.singular, 1u);  // at least the priming period (u1 = 0)
  // Normalised samples: the targets of valid samples lie in [-1, 1] by the models' bounds.
  for (const NetSample& s : set.mass.samples) {
    EXPECT_GE(s.target, -1.0);
    EXPECT_LE(s.target, 1.0);
  }
}

TEST_F(RecordedNeuroFlight, TrainingLowersTheErrorAndIsReproducibleBySeed) {
  TrainingSet set;
  add_flight(*flight_, default_bank_config(), set);
  nn::LmConfig lm{};
  lm.max_epochs = 50;
  EstimatorNet a;
  EstimatorNet b;
  const TrainResult ra = train_network(a, set.dist_x.samples, 7, lm);
  const TrainResult rb = train_network(b, set.dist_x.samples, 7, lm);
  EXPECT_TRUE(ra.finite);
  EXPECT_EQ(ra.samples, set.dist_x.samples.size());
  EXPECT_GT(ra.epochs, 0);
  EXPECT_LT(ra.sse_final, 0.1 * ra.sse_initial);
  EXPECT_EQ(a.params(), b.params());
  EXPECT_EQ(ra.sse_final, rb.sse_final);
}

}  // namespace
}  // namespace windhover::tools
