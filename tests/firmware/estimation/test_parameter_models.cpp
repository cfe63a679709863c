// The parameter models (21)-(23), derived from the dynamics (33), (37), (38): exact on data the
// model generates, and every singular or implausible case reported, never a number.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/estimation/parameter_models.hpp"

namespace {

using namespace windhover::estimation;

constexpr double kB = 3.13e-5;
constexpr double kG = 9.81;

ModelLimits limits() {
  ModelLimits l;
  l.thrust_coeff = kB;
  l.gravity_mps2 = kG;
  l.mass_min_kg = 0.1;
  l.mass_max_kg = 5.0;
  l.dist_max_mps2 = 40.0;
  return l;
}

/// A period flown at constant attitude with true mass m and wind dist (dx, dy, dz): the
/// accelerations (37)-(39) give.
PeriodData period(double m, double roll, double pitch, double u1, double dx, double dy, double dz) {
  PeriodData p;
  p.roll_start_rad = p.roll_end_rad = roll;
  p.pitch_start_rad = p.pitch_end_rad = pitch;
  p.u1_rad2ps2 = u1;
  p.mass_est_kg = m;
  const double f = kB * u1 / m;
  p.acc_mps2[0] = -dx - std::sin(pitch) * std::cos(roll) * f;
  p.acc_mps2[1] = -dy + std::sin(roll) * f;
  p.acc_mps2[2] = -dz - kG + std::cos(pitch) * std::cos(roll) * f;
  return p;
}

TEST(MassTarget, RecoversTheMassFromTheZDynamics) {
  for (double m : {0.52, 1.04, 1.56}) {
    const Target t = mass_target(period(m, 0.1, -0.2, 2.0e5, 0, 0, 0), limits());
    ASSERT_TRUE(t.valid());
    EXPECT_NEAR(t.value, m, 1e-12);
  }
}

TEST(MassTarget, PrintedEq21IsBOverMNotM) {
  // (21) as printed, (Zdd + g) / (u1 c), equals b / m: the docs' reason for the derivation.
  const PeriodData p = period(1.56, 0.05, 0.1, 3.0e5, 0, 0, 0);
  const double c = std::cos(0.1) * std::cos(0.05);
  const double printed = (p.acc_mps2[2] + kG) / (p.u1_rad2ps2 * c);
  EXPECT_NEAR(printed, kB / 1.56, 1e-15);
  EXPECT_NEAR(mass_target(p, limits()).value, 1.56, 1e-12);
}

TEST(MassTarget, WindOnZReadsAsAVirtualMass) {
  // dist_w Z > 0 pushes down: the model sees a heavier vehicle (the paper's Fig. 19 remark).
  const Target t = mass_target(period(0.52, 0, 0, 2.0e5, 0, 0, 3.0), limits());
  ASSERT_TRUE(t.valid());
  EXPECT_GT(t.value, 0.52);
}

TEST(MassTarget, FreeFallIsSingular) {
  PeriodData p = period(0.52, 0, 0, 2.0e5, 0, 0, 0);
  p.acc_mps2[2] = -kG;  // no specific force
  EXPECT_EQ(mass_target(p, limits()).status, TargetStatus::kSingular);
  p.acc_mps2[2] = -kG + 0.99;  // just inside the 1 m/s^2 guard
  EXPECT_EQ(mass_target(p, limits()).status, TargetStatus::kSingular);
  p.acc_mps2[2] = -kG + 1.01;
  EXPECT_NE(mass_target(p, limits()).status, TargetStatus::kSingular);
}

TEST(MassTarget, NoThrustOrInvertedIsSingular) {
  EXPECT_EQ(mass_target(period(0.52, 0, 0, 0.0, 0, 0, 0), limits()).status, TargetStatus::kSingular);
  PeriodData p = period(0.52, 0, 0, 2.0e5, 0, 0, 0);
  p.roll_start_rad = p.roll_end_rad = 1.6;  // cos(phi) < 0: the thrust points down
  EXPECT_EQ(mass_target(p, limits()).status, TargetStatus::kSingular);
}

TEST(MassTarget, OutOfRangeIsImplausible) {
  const Target t = mass_target(period(9.0, 0, 0, 4.0e6, 0, 0, 0), limits());
  EXPECT_EQ(t.status, TargetStatus::kImplausible);
}

TEST(MassTarget, NonFiniteInputIsReported) {
  PeriodData p = period(0.52, 0, 0, 2.0e5, 0, 0, 0);
  p.acc_mps2[2] = std::nan("");
  EXPECT_FALSE(mass_target(p, limits()).valid());
}

TEST(DistTargets, RecoverTheWindFromTheXYDynamics) {
  const PeriodData p = period(0.52, 0.2, -0.3, 2.5e5, 12.0, -7.5, 3.0);
  const Target x = dist_x_target(p, limits());
  const Target y = dist_y_target(p, limits());
  ASSERT_TRUE(x.valid());
  ASSERT_TRUE(y.valid());
  EXPECT_NEAR(x.value, 12.0, 1e-12);
  EXPECT_NEAR(y.value, -7.5, 1e-12);
}

TEST(DistTargets, UseTheMassEstimateTheControllerUsed) {
  // With a wrong mass estimate the target is wrong in exactly the way (20) compensates.
  PeriodData p = period(0.52, 0.0, -0.3, 2.5e5, 5.0, 0, 0);
  p.mass_est_kg = 1.04;
  const double expect = -std::sin(-0.3) * kB * 2.5e5 / 1.04 - p.acc_mps2[0];
  EXPECT_NEAR(dist_x_target(p, limits()).value, expect, 1e-12);
}

TEST(DistTargets, NoMassEstimateIsSingular) {
  PeriodData p = period(0.52, 0.1, 0.1, 2.0e5, 1, 1, 0);
  p.mass_est_kg = 0.0;
  EXPECT_EQ(dist_x_target(p, limits()).status, TargetStatus::kSingular);
  EXPECT_EQ(dist_y_target(p, limits()).status, TargetStatus::kSingular);
  p.mass_est_kg = -1.0;
  EXPECT_EQ(dist_x_target(p, limits()).status, TargetStatus::kSingular);
}

TEST(DistTargets, BeyondThePhysicalBoundIsImplausible) {
  const PeriodData p = period(0.52, 0.0, 0.0, 2.0e5, 55.0, 0, 0);
  EXPECT_EQ(dist_x_target(p, limits()).status, TargetStatus::kImplausible);
}

TEST(DistTargets, TrapezoidalAttitudeMatchesAnAttitudeRamp) {
  // Over a period the attitude moves; the period-mean acceleration of a linear ramp is best
  // matched by the mean of the ends (second-order accurate), which the model uses.
  PeriodData p;
  p.roll_start_rad = 0.0;
  p.roll_end_rad = 0.02;
  p.u1_rad2ps2 = 2.0e5;
  p.mass_est_kg = 0.52;
  const double f = kB * p.u1_rad2ps2 / 0.52;
  // Mean of sin(phi(t)) f over the ramp, by Simpson's rule (exact enough here).
  const double mean_sin = (std::sin(0.0) + 4 * std::sin(0.01) + std::sin(0.02)) / 6.0;
  p.acc_mps2[1] = mean_sin * f;  // no wind
  EXPECT_NEAR(dist_y_target(p, limits()).value, 0.0, 1e-5 * f);
}

}  // namespace
