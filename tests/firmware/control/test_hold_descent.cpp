#include "firmware/control/hold_descent.hpp"

#include <gtest/gtest.h>

#include "firmware/control/vehicle.hpp"

namespace windhover::control {
namespace {

constexpr HoldDescentGains kGains{1.0, 2.0, 1.0};  // 1 m/s down, k = 2 /s, Ki = 1 /s^2

TEST(HoldDescent, DampsHorizontalVelocityAndCarriesTheZIntegral) {
  HoldDescent h(kGains, kTs_s);
  const HoldCommand c = h.update({0.5, -0.25, -1.0}, 3.0, true);
  EXPECT_DOUBLE_EQ(c.rx_mps2, -2.0 * 0.5);
  EXPECT_DOUBLE_EQ(c.ry_mps2, -2.0 * -0.25);
  // At the set descent speed the speed error is zero: rZ is the Z PID's integral alone.
  EXPECT_DOUBLE_EQ(c.rz_mps2, 3.0);
  EXPECT_DOUBLE_EQ(h.integral_mps2(), 0.0);
}

TEST(HoldDescent, IntegratesTheSpeedErrorOnlyWhenTold) {
  HoldDescent h(kGains, kTs_s);
  // Falling at 3 m/s: error -1 - (-3) = +2 m/s, so rZ pushes up.
  const HoldCommand first = h.update({0.0, 0.0, -3.0}, 0.0, true);
  EXPECT_NEAR(h.integral_mps2(), 1.0 * kTs_s * 2.0, 1e-15);
  EXPECT_NEAR(first.rz_mps2, 2.0 * 2.0 + 1.0 * kTs_s * 2.0, 1e-12);
  const Real held = h.integral_mps2();
  (void)h.update({0.0, 0.0, -3.0}, 0.0, false);  // a predicted tick: the integral holds
  EXPECT_DOUBLE_EQ(h.integral_mps2(), held);
}

TEST(HoldDescent, SpeedIntegralIsBoundedByGravity) {
  HoldDescent h(kGains, kTs_s);
  for (int i = 0; i < 100'000; ++i) (void)h.update({0.0, 0.0, -50.0}, 0.0, true);
  EXPECT_DOUBLE_EQ(h.integral_mps2(), kGravity_mps2);
  for (int i = 0; i < 100'000; ++i) (void)h.update({0.0, 0.0, 50.0}, 0.0, true);
  EXPECT_DOUBLE_EQ(h.integral_mps2(), -kGravity_mps2);
}

}  // namespace
}  // namespace windhover::control
