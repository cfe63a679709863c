// The estimator slot (mode by mode, the oracle's fallback) and the input taps against literal
// expected arrays from hand-made periods.
#include "firmware/estimation/estimator_slot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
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
  BankConfig paper;
  paper.bootstrap = Bootstrap::kNone;  // the paper's rule: the nominal values while collecting
  const auto slot = std::make_unique<EstimatorSlot>(Mode::kNeuro, paper);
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

/// A hover-like period of a vehicle of true mass m_kg (no wind), the thrust varied a little so
/// that the networks see some excitation; mass_est_kg: what the controller used.
PeriodData hover(double m_kg, double t_s, double mass_est_kg) {
  const double b = control::VehicleParams{}.thrust_coeff_Ns2;
  PeriodData p;
  p.roll_start_rad = p.roll_end_rad = 0.02 * std::sin(3 * t_s);
  p.pitch_start_rad = p.pitch_end_rad = 0.02 * std::cos(2 * t_s);
  p.u1_rad2ps2 = (m_kg * control::kGravity_mps2 + 0.3 * std::sin(5 * t_s)) / b;
  p.mass_est_kg = mass_est_kg;
  const double f = b * p.u1_rad2ps2 / m_kg;
  p.acc_mps2[0] = -std::sin(p.pitch_start_rad) * std::cos(p.roll_start_rad) * f;
  p.acc_mps2[1] = std::sin(p.roll_start_rad) * f;
  p.acc_mps2[2] = -control::kGravity_mps2 + std::cos(p.pitch_start_rad) * std::cos(p.roll_start_rad) * f;
  return p;
}

TEST(EstimatorSlot, BootstrapNamesComeFromOneTable) {
  ASSERT_EQ(kBootstrapNames.size(), 3u);
  for (const BootstrapInfo& b : kBootstraps) {
    EXPECT_EQ(bootstrap_from_name(b.name), b.bootstrap);
    EXPECT_EQ(name(b.bootstrap), b.name);
  }
  EXPECT_FALSE(bootstrap_from_name("nominal").has_value());
  EXPECT_EQ(BankConfig{}.bootstrap, Bootstrap::kRls);  // the default (docs/estimators.md)
}

// With a bootstrap the classic estimator gives the estimates while the networks collect: the
// same numbers, bit for bit, as that estimator alone fed the same periods; the mass counts as
// an adapting estimate from the first sample (no Z hand-over needed), the network share is 0.
TEST(EstimatorSlot, BootstrapSuppliesTheClassicEstimatesWhileTheNetworksCollect) {
  for (const Bootstrap bs : {Bootstrap::kRls, Bootstrap::kDob}) {
    BankConfig cfg;
    cfg.bootstrap = bs;
    DobConfig dob;  // the flight task's rule on Table 2's gains
    dob.ts_s = 0.01;
    dob.bandwidth_radps = {dob_bandwidth_rule_radps(8, 8, 0.01), dob_bandwidth_rule_radps(8, 8, 0.01),
                           dob_bandwidth_rule_radps(2, 2, 0.01)};
    const auto neuro = std::make_unique<EstimatorSlot>(Mode::kNeuro, cfg, dob);
    const auto classic =
        std::make_unique<EstimatorSlot>(bs == Bootstrap::kRls ? Mode::kRls : Mode::kDob, cfg, dob);
    EXPECT_EQ(neuro->bootstrap(), bs);
    EXPECT_EQ(classic->bootstrap(), Bootstrap::kNone);
    Estimates e;
    for (int k = 0; k < 150; ++k) {
      const PeriodData p = hover(1.56, 0.01 * k, k == 0 ? 0.52 : e.mass_kg);  // three times the belief
      e = neuro->current(&p);
      const Estimates c = classic->current(&p);
      ASSERT_EQ(e.mass_kg, c.mass_kg) << k;
      ASSERT_EQ(e.dist_x_mps2, c.dist_x_mps2) << k;
      ASSERT_EQ(e.dist_y_mps2, c.dist_y_mps2) << k;
      ASSERT_TRUE(e.mass_learned) << k;
      ASSERT_EQ(e.mass_network_share, 0.0) << k;
    }
    EXPECT_NEAR(e.mass_kg, 1.56, 0.05) << name(bs);  // read long before the networks could
    EXPECT_EQ(neuro->baseline_counters().mass.samples, 150u);
    EXPECT_EQ(neuro->bank().snapshot_counters().mass.samples, 150u);  // the networks collect meanwhile
  }
}

// Once a network has trained, its estimate takes over linearly over bootstrap_blend_ticks:
// estimate = classic + w (network - classic), w growing by 1 / blend ticks per sample, checked
// against a bootstrap-free neuro slot and an rls slot fed the same periods; no sample moves the
// estimate by more than the two sources' own moves plus 1 / blend ticks of their difference.
TEST(EstimatorSlot, TrainedNetworkTakesOverByALinearBlend) {
  BankConfig cfg;
  cfg.bootstrap = Bootstrap::kRls;
  cfg.bootstrap_blend_ticks = 50;
  BankConfig none = cfg;
  none.bootstrap = Bootstrap::kNone;
  const auto slot = std::make_unique<EstimatorSlot>(Mode::kNeuro, cfg);
  const auto net = std::make_unique<EstimatorSlot>(Mode::kNeuro, none);
  const auto rls = std::make_unique<EstimatorSlot>(Mode::kRls, cfg);
  Estimates e, n, c, e0, n0, c0;
  int ready_at = -1;
  int full_at = -1;
  double worst_excess_kg = 0.0;
  for (int k = 0; k < 500; ++k) {
    const PeriodData p = hover(0.78, 0.01 * k, k == 0 ? 0.52 : e.mass_kg);  // 1.5 times the belief
    e0 = e;
    n0 = n;
    c0 = c;
    e = slot->current(&p);
    n = net->current(&p);
    c = rls->current(&p);
    // The sample whose estimate first came from the trained network (the same networks, the
    // same data in both slots).
    if (n.mass_learned && ready_at < 0) ready_at = k;
    if (ready_at < 0) {
      ASSERT_EQ(e.mass_kg, c.mass_kg) << k;
      continue;
    }
    const double w = std::min(1.0, (k - ready_at + 1) / 50.0);
    ASSERT_NEAR(e.mass_network_share, w, 1e-12) << k;
    ASSERT_NEAR(e.mass_kg, c.mass_kg + w * (n.mass_kg - c.mass_kg), 1e-12) << k;
    if (w == 1.0 && full_at < 0) full_at = k;
    if (k > ready_at) {
      const double bound = std::fabs(n.mass_kg - n0.mass_kg) + std::fabs(c.mass_kg - c0.mass_kg) +
                           std::fabs(n0.mass_kg - c0.mass_kg) / 50.0;
      worst_excess_kg = std::max(worst_excess_kg, std::fabs(e.mass_kg - e0.mass_kg) - bound);
    }
  }
  ASSERT_GT(ready_at, 199);  // after the 2 s of collection
  EXPECT_EQ(full_at, ready_at + 49);
  EXPECT_LE(worst_excess_kg, 1e-12);
  EXPECT_EQ(e.mass_kg, n.mass_kg);  // the network's alone once the blend is complete
  EXPECT_NEAR(e.mass_kg, 0.78, 0.03);
}

}  // namespace
}  // namespace windhover::estimation
