#include "firmware/control/position_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace windhover::control {
namespace {

constexpr double kB = 3.13e-5;
constexpr double kM = 0.52;

TEST(CollectiveCommand, HoverLevelGivesWeightOverB) {
  const auto u1 = collective_command(0.0, kM, kB, 1.0);
  EXPECT_FALSE(u1.intervened);
  EXPECT_NEAR(u1.value * kB, kM * kGravity_mps2, 1e-12);
}

TEST(CollectiveCommand, TiltCompensationAndItsSingularEdge) {
  const double upright = (1.0 + kGravity_mps2) * kM / kB;
  // Just above the threshold: compensated.
  const double c_in = 2.0 * kMinTiltCosine;
  const auto in = collective_command(1.0, kM, kB, c_in);
  EXPECT_FALSE(in.intervened);
  EXPECT_NEAR(in.value, upright / c_in, 1e-6 * upright / c_in);
  // At zero, just below the threshold, negative zero, NaN: first branch of (18).
  for (double c : {0.0, -0.0, 0.5 * kMinTiltCosine, -0.5 * kMinTiltCosine,
                   std::numeric_limits<double>::quiet_NaN()}) {
    const auto g = collective_command(1.0, kM, kB, c);
    EXPECT_TRUE(g.intervened) << c;
    EXPECT_DOUBLE_EQ(g.value, upright) << c;
  }
}

TEST(RollReference, InvertsEquation14) {
  const double thrust = kM * 12.0;
  const auto r = roll_reference(1.5, 0.5, kM, thrust, 0.0);
  EXPECT_FALSE(r.intervened);
  EXPECT_NEAR(std::sin(r.value) * thrust / kM, 2.0, 1e-12);  // (14): Ydd = sin(phi) b u1 / m
}

TEST(RollReference, ZeroThrustHoldsPrevious) {
  for (double thrust : {0.0, -0.0, 0.5 * kMinThrust_N, -0.5 * kMinThrust_N}) {
    const auto r = roll_reference(1.0, 0.0, kM, thrust, 0.123);
    EXPECT_TRUE(r.intervened) << thrust;
    EXPECT_EQ(r.value, 0.123);
  }
  const auto just_in = roll_reference(1e-12, 0.0, kM, 2.0 * kMinThrust_N, 0.123);
  EXPECT_FALSE(just_in.intervened);
}

TEST(RollReference, AsinArgumentOutsideUnitIntervalIsClamped) {
  const double thrust = kM * 10.0;  // argument = a / 10
  const auto at_edge = roll_reference(10.0, 0.0, kM, thrust, 0.0);
  EXPECT_NEAR(at_edge.value, std::asin(1.0), 1e-7);
  const auto beyond = roll_reference(10.0 * (1.0 + 1e-9), 0.0, kM, thrust, 0.0);
  EXPECT_TRUE(beyond.intervened);
  EXPECT_DOUBLE_EQ(beyond.value, std::asin(1.0));
  const auto below = roll_reference(-25.0, 0.0, kM, thrust, 0.0);
  EXPECT_TRUE(below.intervened);
  EXPECT_DOUBLE_EQ(below.value, -std::asin(1.0));
  const auto inside = roll_reference(10.0 * (1.0 - 1e-9), 0.0, kM, thrust, 0.0);
  EXPECT_FALSE(inside.intervened);
}

TEST(PitchReference, InvertsEquation13AndGuardsCosRollZero) {
  const double thrust = kM * 11.0;
  const double cos_roll = std::cos(0.2);
  const auto p = pitch_reference(2.0, -0.5, kM, thrust, cos_roll, 0.0);
  EXPECT_FALSE(p.intervened);
  // (13): Xdd = -sin(theta) cos(phi) b u1 / m must equal rX + distX.
  EXPECT_NEAR(-std::sin(p.value) * cos_roll * thrust / kM, 1.5, 1e-12);
  const auto held = pitch_reference(2.0, 0.0, kM, thrust, 0.0, -0.05);
  EXPECT_TRUE(held.intervened);
  EXPECT_EQ(held.value, -0.05);
}

TEST(PositionLaw, HoldsReferencesThroughZeroThrust) {
  VehicleParams v;
  PositionLaw law(v);
  PositionLawInput in;
  in.mass_est_kg = kM;
  in.ry_mps2 = 1.0;
  in.rx_mps2 = -1.0;
  const auto first = law.update(in);
  EXPECT_FALSE(first.roll_guarded);
  EXPECT_GT(first.roll_ref_rad, 0.0);
  EXPECT_GT(first.pitch_ref_rad, 0.0);
  in.rz_mps2 = -kGravity_mps2;  // u1 = 0 exactly
  const auto second = law.update(in);
  EXPECT_EQ(second.u1_rad2ps2, 0.0);
  EXPECT_TRUE(second.roll_guarded);
  EXPECT_TRUE(second.pitch_guarded);
  EXPECT_EQ(second.roll_ref_rad, first.roll_ref_rad);
  EXPECT_EQ(second.pitch_ref_rad, first.pitch_ref_rad);
}

}  // namespace
}  // namespace windhover::control
