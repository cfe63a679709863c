// The classic baselines of the estimator slot (firmware/estimation/disturbance_observer.*,
// rls_estimator.*): their setting rules, convergence on the parameter models' exact samples,
// the observer's first-order response, and each protection path, counted.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/estimation/disturbance_observer.hpp"
#include "firmware/estimation/estimator_slot.hpp"
#include "firmware/estimation/rls_estimator.hpp"

namespace {

using namespace windhover::estimation;
using windhover::Real;

// Tolerances that hold in the float build too.
constexpr double kTol = std::is_same_v<Real, float> ? 2e-4 : 1e-9;

BankConfig bank() { return BankConfig{}; }

/// A period of level flight (attitude 0) of a vehicle of true mass m_true under a horizontal
/// disturbance acceleration (dist of (22)/(23): the model acceleration minus the measured one)
/// and thrust u1 that holds it at hover: Zdd = c b u1 / m_true - g.
PeriodData hover(const BankConfig& b, Real m_true, Real m_est, Real dist_x, Real dist_y) {
  PeriodData p;
  p.u1_rad2ps2 = m_est * windhover::control::kGravity_mps2 / b.vehicle.thrust_coeff_Ns2;  // what (18) commands with m_est
  p.acc_mps2[2] = b.vehicle.thrust_coeff_Ns2 * p.u1_rad2ps2 / m_true - windhover::control::kGravity_mps2;
  p.acc_mps2[0] = -dist_x;
  p.acc_mps2[1] = -dist_y;
  p.mass_est_kg = m_est;
  return p;
}

DobConfig dob_rule() {
  DobConfig d;
  d.ts_s = Real(0.01);
  d.bandwidth_radps = {dob_bandwidth_rule_radps(Real(8), Real(8), d.ts_s),
                       dob_bandwidth_rule_radps(Real(8), Real(8), d.ts_s),
                       dob_bandwidth_rule_radps(Real(2), Real(2), d.ts_s)};
  return d;
}

TEST(DobBandwidthRule, FiveTimesTheFastestPolePositionLoopAtMostATenthOfTheSamplingRate) {
  // s^2 + 8 s + 8: poles -1.17 and -6.83 rad/s.
  EXPECT_NEAR(dob_bandwidth_rule_radps(8, 8, Real(0.01)), 5.0 * (4.0 + std::sqrt(8.0)), 1e-4);
  // s^2 + 2 s + 2: a complex pair of magnitude sqrt(2).
  EXPECT_NEAR(dob_bandwidth_rule_radps(2, 2, Real(0.01)), 5.0 * std::sqrt(2.0), 1e-4);
  // Gains so high that five times the pole passes a tenth of 2 pi / Ts: the cap.
  EXPECT_NEAR(dob_bandwidth_rule_radps(400, 40, Real(0.01)), 0.1 * 2.0 * M_PI / 0.01, 1e-3);
  // No loop, no rule: 0 (the observer then stays at its prior).
  EXPECT_EQ(dob_bandwidth_rule_radps(0, 8, Real(0.01)), Real(0));
  EXPECT_EQ(dob_bandwidth_rule_radps(8, 8, Real(0)), Real(0));
}

TEST(DisturbanceObserver, FirstOrderResponseToAStepDisturbance) {
  const BankConfig b = bank();
  DisturbanceObserver d;
  d.configure(b, dob_rule());
  const double a = 1.0 - std::exp(-static_cast<double>(dob_rule().bandwidth_radps[0]) * 0.01);
  EXPECT_NEAR(d.gain(0), a, kTol);
  // A 5 m/s^2 step on X: after k samples the estimate is 5 (1 - (1 - a)^k), as Q(s) = w/(s+w).
  for (int k = 1; k <= 40; ++k) {
    const BaselineEstimates e = d.step(hover(b, b.nominal_mass_kg(), b.nominal_mass_kg(), 5, -3));
    EXPECT_NEAR(e.dist_x_mps2, 5.0 * (1.0 - std::pow(1.0 - a, k)), 1e-3) << k;
    EXPECT_NEAR(e.dist_y_mps2, -3.0 * (1.0 - std::pow(1.0 - a, k)), 1e-3) << k;
    EXPECT_NEAR(e.mass_kg, b.nominal_mass_kg(), kTol) << k;  // no vertical disturbance
  }
  EXPECT_EQ(d.counters().dist_x.samples, 40u);
  EXPECT_EQ(d.counters().dist_x.rate_limited, 0u);
}

TEST(DisturbanceObserver, ReadsATripledMassThroughTheZChannel) {
  const BankConfig b = bank();
  DisturbanceObserver d;
  d.configure(b, dob_rule());
  const Real m_true = 3 * b.nominal_mass_kg();
  Real m_est = b.nominal_mass_kg();
  // The closed loop: the thrust of each period is what (18) commands with the last estimate.
  const double a = static_cast<double>(d.gain(2));
  for (int k = 1; k <= 300; ++k) {
    m_est = d.step(hover(b, m_true, m_est, 0, 0)).mass_kg;
    // rho = m_nom / m - 1 = -2/3 whatever the thrust: a first-order step in 1 / m.
    const double rho = -2.0 / 3.0 * (1.0 - std::pow(1.0 - a, k));
    EXPECT_NEAR(m_est, static_cast<double>(b.nominal_mass_kg()) / (1.0 + rho), 1e-3) << k;
  }
  EXPECT_NEAR(m_est, m_true, 1e-3);
  EXPECT_EQ(d.counters().mass.samples, 300u);
  EXPECT_EQ(d.counters().mass.rate_limited, 0u);
}

TEST(DisturbanceObserver, DropsWhatTheParameterModelsDropAndHoldsTheEstimate) {
  const BankConfig b = bank();
  DisturbanceObserver d;
  d.configure(b, dob_rule());
  for (int k = 0; k < 50; ++k) (void)d.step(hover(b, b.nominal_mass_kg(), b.nominal_mass_kg(), 2, 0));
  const BaselineEstimates before = d.hold();
  EXPECT_EQ(d.counters().held_ticks, 1u);

  PeriodData nan = hover(b, b.nominal_mass_kg(), b.nominal_mass_kg(), 2, 0);
  nan.acc_mps2[0] = std::numeric_limits<Real>::quiet_NaN();
  nan.acc_mps2[2] = std::numeric_limits<Real>::quiet_NaN();
  BaselineEstimates e = d.step(nan);
  EXPECT_EQ(e.dist_x_mps2, before.dist_x_mps2);
  EXPECT_EQ(e.mass_kg, before.mass_kg);
  EXPECT_EQ(d.counters().dist_x.non_finite_targets, 1u);
  EXPECT_GE(d.counters().mass.singular + d.counters().mass.non_finite_targets, 1u);

  PeriodData no_thrust = hover(b, b.nominal_mass_kg(), b.nominal_mass_kg(), 2, 0);
  no_thrust.u1_rad2ps2 = 0;
  e = d.step(no_thrust);  // no mass from it (X and Y still learn: no thrust, no tilt force)
  EXPECT_EQ(e.mass_kg, before.mass_kg);
  EXPECT_EQ(d.counters().mass.singular, 2u);

  const Real x_before = e.dist_x_mps2;
  PeriodData gust = hover(b, b.nominal_mass_kg(), b.nominal_mass_kg(), 100, 0);  // |dist| > 40
  e = d.step(gust);
  EXPECT_EQ(e.dist_x_mps2, x_before);
  EXPECT_EQ(d.counters().dist_x.implausible, 1u);
  EXPECT_TRUE(std::isfinite(d.disturbance_mps2(0)));
}

TEST(DisturbanceObserver, EstimatesAreRateLimitedAndBounded) {
  const BankConfig b = bank();
  DobConfig fast = dob_rule();
  fast.bandwidth_radps = {Real(1e6), Real(1e6), Real(1e6)};  // gain 1: the raw residual
  DisturbanceObserver d;
  d.configure(b, fast);
  EXPECT_EQ(d.gain(0), Real(1));
  BaselineEstimates e = d.step(hover(b, b.nominal_mass_kg(), b.nominal_mass_kg(), 35, 0));
  EXPECT_NEAR(e.dist_x_mps2, b.dist_step_mps2, kTol);  // 10 m/s^2 per tick
  EXPECT_EQ(d.counters().dist_x.rate_limited, 1u);
  // A very heavy vehicle: the mass estimate climbs by mass_step_kg per tick to mass_max_kg.
  Real m = b.nominal_mass_kg();
  for (int k = 0; k < 10; ++k) m = d.step(hover(b, Real(2.0), m, 0, 0)).mass_kg;
  EXPECT_LE(m, b.mass_max_kg());
  EXPECT_GE(d.counters().mass.rate_limited, 1u);
}

TEST(DisturbanceObserver, AnUnconfiguredBandwidthLeavesTheAxisAtItsPrior) {
  const BankConfig b = bank();
  DisturbanceObserver d;
  d.configure(b, DobConfig{});  // bandwidth 0, Ts 0
  const BaselineEstimates e = d.step(hover(b, 3 * b.nominal_mass_kg(), b.nominal_mass_kg(), 5, 5));
  EXPECT_EQ(e.dist_x_mps2, Real(0));
  EXPECT_NEAR(e.mass_kg, b.nominal_mass_kg(), kTol);
}

TEST(RlsForgetting, MemoryOfTheNeuralWindows) {
  EXPECT_EQ(forgetting_for_memory(4), Real(0.75));
  EXPECT_EQ(forgetting_for_memory(8), Real(0.875));
  EXPECT_EQ(RlsConfig{}.lambda_mass, forgetting_for_memory(kMassWindow));
  EXPECT_EQ(RlsConfig{}.lambda_dist, forgetting_for_memory(kDistWindow));
  EXPECT_EQ(forgetting_for_memory(0), Real(1));
}

TEST(RlsEstimator, ConvergesToATripledMassAndAConstantDisturbance) {
  const BankConfig b = bank();
  RlsEstimator r;
  r.configure(b, RlsConfig{});
  const Real m_true = 3 * b.nominal_mass_kg();
  Real m = b.nominal_mass_kg();
  BaselineEstimates e{};
  for (int k = 0; k < 100; ++k) {
    e = r.step(hover(b, m_true, m, 4, -6));
    m = e.mass_kg;
  }
  EXPECT_NEAR(e.mass_kg, m_true, 1e-3);
  EXPECT_NEAR(e.dist_x_mps2, 4.0, 1e-3);
  EXPECT_NEAR(e.dist_y_mps2, -6.0, 1e-3);
  // Steady state of a constant regressor: P = (1 - lambda) (the gain), from P0 = (2 dist_max)^2.
  EXPECT_NEAR(r.dist_x().covariance(), 1.0 - 0.875, 1e-6);
  EXPECT_EQ(r.counters().mass.samples, 100u);
}

TEST(RlsEstimator, FirstSampleGainIsAboutOne) {
  const BankConfig b = bank();
  RlsEstimator r;
  r.configure(b, RlsConfig{});
  // P0 = (2 dist_max)^2 = 6400 against lambda 0.875: k = 6400 / 6400.875.
  const BaselineEstimates e = r.step(hover(b, b.nominal_mass_kg(), b.nominal_mass_kg(), 3, 0));
  EXPECT_NEAR(e.dist_x_mps2, 3.0 * 6400.0 / 6400.875, 1e-3);
}

TEST(ScalarRls, NonFiniteSampleResetsToThePriorAndIsCounted) {
  ScalarRls s;
  s.configure(Real(2), Real(100), Real(-10), Real(10), Real(0.9));
  BaselineChannelCounters c;
  EXPECT_TRUE(s.update(1, 5, c));
  EXPECT_NE(s.value(), Real(2));
  EXPECT_FALSE(s.update(1, std::numeric_limits<Real>::quiet_NaN(), c));
  EXPECT_EQ(s.value(), Real(2));
  EXPECT_EQ(s.covariance(), Real(100));
  EXPECT_EQ(c.resets_non_finite, 1u);
}

TEST(ScalarRls, CovarianceDoesNotWindUpWithoutExcitationAndValueIsProjected) {
  ScalarRls s;
  s.configure(Real(0), Real(100), Real(-10), Real(10), Real(0.5));
  BaselineChannelCounters c;
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(s.update(0, 1, c));  // phi = 0: P / lambda each time
  EXPECT_EQ(s.covariance(), Real(100));
  EXPECT_EQ(c.projected, 200u);
  c = {};
  EXPECT_TRUE(s.update(1, 1000, c));  // far outside [-10, 10]
  EXPECT_EQ(s.value(), Real(10));
  EXPECT_EQ(c.projected, 1u);
}

TEST(EstimatorSlot, EveryModeNameRoundTripsAndUnknownNamesAreRefused) {
  for (std::string_view n : kModeNames) {
    const auto m = mode_from_name(n);
    ASSERT_TRUE(m.has_value()) << n;
    EXPECT_EQ(name(*m), n);
  }
  EXPECT_FALSE(mode_from_name("DOB").has_value());
  EXPECT_FALSE(mode_from_name("").has_value());
}

TEST(EstimatorSlot, TheRegistryHoldsEveryModeOnceWithItsOwnNameAndSummary) {
  for (Mode mode : {Mode::kNominal, Mode::kNeuro, Mode::kOracle, Mode::kDob, Mode::kRls}) {
    int entries = 0;
    for (const ModeInfo& m : kModes) entries += m.mode == mode ? 1 : 0;
    EXPECT_EQ(entries, 1) << name(mode);
  }
  for (std::size_t i = 0; i < kModes.size(); ++i) {
    EXPECT_FALSE(kModes[i].summary.empty()) << kModes[i].name;
    EXPECT_EQ(kModeNames[i], kModes[i].name);
    for (std::size_t j = i + 1; j < kModes.size(); ++j) EXPECT_NE(kModes[i].name, kModes[j].name);
  }
}

TEST(EstimatorSlot, BaselineModesFeedTheirEstimatesAndHoldWithoutAPeriod) {
  const BankConfig b = bank();
  for (Mode mode : {Mode::kDob, Mode::kRls}) {
    EstimatorSlot slot(mode, b, dob_rule(), RlsConfig{});
    const PeriodData p = hover(b, b.nominal_mass_kg(), b.nominal_mass_kg(), 6, 0);
    Estimates e{};
    for (int k = 0; k < 100; ++k) e = slot.current(&p);
    EXPECT_NEAR(e.dist_x_mps2, 6.0, 1e-3) << name(mode);
    const Estimates held = slot.current(nullptr);
    EXPECT_EQ(held.dist_x_mps2, e.dist_x_mps2);
    EXPECT_EQ(slot.baseline_counters().held_ticks, 1u);
    EXPECT_EQ(slot.baseline_counters().dist_x.samples, 100u);
  }
  EstimatorSlot neuro(Mode::kNeuro, b);
  EXPECT_EQ(neuro.baseline_counters().dist_x.samples, 0u);
}

}  // namespace
