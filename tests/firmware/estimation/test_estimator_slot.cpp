// The estimator slot (mode by mode, the oracle's fallback) and the input taps against literal
// expected arrays from hand-made periods.
#include "firmware/estimation/estimator_slot.hpp"

#include <gtest/gtest.h>

#include <array>
#include <memory>

namespace windhover::estimation {
namespace {

PeriodData period(double ax, double ay, double az, double pitch_start, double roll_start) {
  PeriodData p;
  p.acc_mps2[0] = ax;
  p.acc_mps2[1] = ay;
  p.acc_mps2[2] = az;
  p.pitch_start_rad = pitch_start;
  p.roll_start_rad = roll_start;
  return p;
}

void expect_inputs(const std::array<double, kNetInputs>& got, const std::array<double, kNetInputs>& want,
                   const char* what) {
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_DOUBLE_EQ(got[i], want[i]) << what << " input " << i;
}

TEST(InputTaps, TwoTapsOfAccelerationAndTheAnglesAtThePeriodStart) {
  InputTaps taps;
  const double cc1 = 0.975170327201816;  // cos(0.1) cos(0.2)
  const double cc2 = 0.879923176281257;  // cos(0.3) cos(-0.4)
  // The first period fills the older taps with itself.
  InputTaps::Inputs in = taps.push(period(1.0, 2.0, 3.0, 0.1, 0.2));
  expect_inputs(in.mass, {3.0, 3.0, cc1, cc1}, "mass 1");
  expect_inputs(in.dist_x, {1.0, 1.0, 0.1, 0.2}, "x 1");
  expect_inputs(in.dist_y, {2.0, 2.0, 0.1, 0.2}, "y 1");
  in = taps.push(period(4.0, 5.0, 6.0, 0.3, -0.4));
  expect_inputs(in.mass, {6.0, 3.0, cc2, cc1}, "mass 2");
  expect_inputs(in.dist_x, {4.0, 1.0, 0.3, -0.4}, "x 2");
  expect_inputs(in.dist_y, {5.0, 2.0, 0.3, -0.4}, "y 2");
  in = taps.push(period(-1.0, -2.0, -3.0, 0.0, 0.0));
  expect_inputs(in.mass, {-3.0, 6.0, 1.0, cc2}, "mass 3");
  expect_inputs(in.dist_x, {-1.0, 4.0, 0.0, 0.0}, "x 3");
  expect_inputs(in.dist_y, {-2.0, 5.0, 0.0, 0.0}, "y 3");
  // After a reset the next period fills the history again.
  taps.reset();
  in = taps.push(period(7.0, 8.0, 9.0, 0.0, 0.0));
  expect_inputs(in.mass, {9.0, 9.0, 1.0, 1.0}, "mass after reset");
  expect_inputs(in.dist_x, {7.0, 7.0, 0.0, 0.0}, "x after reset");
}

TEST(EstimatorSlot, NominalGivesTheBelievedMassAndNoDisturbanceWhateverItIsTold) {
  BankConfig cfg;
  cfg.vehicle.mass_kg = 0.75;
  const auto slot = std::make_unique<EstimatorSlot>(Mode::kNominal, cfg);
  slot->set_truth({1.5, 2.0, -3.0, 0.5});
  const PeriodData p = period(0.0, 0.0, 0.0, 0.0, 0.0);
  for (const PeriodData* pp : {static_cast<const PeriodData*>(nullptr), &p}) {
    const Estimates e = slot->current(pp);
    EXPECT_EQ(e.mass_kg, 0.75);
    EXPECT_EQ(e.dist_x_mps2, 0.0);
    EXPECT_EQ(e.dist_y_mps2, 0.0);
  }
  EXPECT_EQ(slot->oracle_fallbacks(), 0u);
}

TEST(EstimatorSlot, OracleFallsBackToNominalUntilTruthArrivesAndCountsIt) {
  const auto slot = std::make_unique<EstimatorSlot>(Mode::kOracle, BankConfig{});
  Estimates e = slot->current(nullptr);
  EXPECT_EQ(e.mass_kg, 0.52);  // the paper's vehicle, from control::VehicleParams
  EXPECT_EQ(e.dist_x_mps2, 0.0);
  e = slot->current(nullptr);
  EXPECT_EQ(slot->oracle_fallbacks(), 2u);
  slot->set_truth({1.56, 2.5, -1.25, 0.5});
  e = slot->current(nullptr);
  EXPECT_EQ(e.mass_kg, 1.56);
  EXPECT_EQ(e.dist_x_mps2, 2.5);
  EXPECT_EQ(e.dist_y_mps2, -1.25);
  EXPECT_EQ(slot->oracle_fallbacks(), 2u);
}

TEST(EstimatorSlot, NeuroHoldsTheNominalMassWhileCollectingAndLearnsOnlyFromPeriods) {
  const auto slot = std::make_unique<EstimatorSlot>(Mode::kNeuro, BankConfig{});
  slot->set_truth({9.0, 9.0, 9.0, 9.0});  // ignored: the networks never see the truth
  const Estimates held = slot->current(nullptr);
  EXPECT_EQ(held.mass_kg, 0.52);
  EXPECT_EQ(held.dist_x_mps2, 0.0);
  EXPECT_EQ(slot->bank().snapshot_counters().mass.samples, 0u);
  PeriodData p = period(0.0, 0.0, 0.0, 0.0, 0.0);
  p.u1_rad2ps2 = 0.52 * 9.81 / 3.13e-5;  // hover thrust for 0.52 kg
  p.mass_est_kg = 0.52;
  const Estimates e = slot->current(&p);
  EXPECT_EQ(e.mass_kg, 0.52);  // still collecting the offline set
  EXPECT_EQ(slot->bank().snapshot_counters().mass.samples, 1u);
  EXPECT_EQ(slot->oracle_fallbacks(), 0u);
}

}  // namespace
}  // namespace windhover::estimation
