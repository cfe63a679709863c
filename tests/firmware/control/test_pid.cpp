#include "firmware/control/pid.hpp"

#include <gtest/gtest.h>

namespace windhover::control {
namespace {

TEST(Pid, FirstSamplePrimesDerivativeNoKick) {
  Pid pid({2.0, 2.0, 0.9}, 0.01);
  EXPECT_DOUBLE_EQ(pid.update(5.0), 10.0);  // Kp e, no derivative kick, I_0 = 0
}

TEST(Pid, ForwardEulerIntegralAndBackwardDifference) {
  Pid pid({2.0, 2.0, 0.9}, 0.01);
  pid.update(5.0);
  // I_1 = 0.9 * 0.01 * 5, D = 2 * (4 - 5) / 0.01
  EXPECT_NEAR(pid.update(4.0), 2.0 * 4.0 + 0.045 - 200.0, 1e-12);
  EXPECT_NEAR(pid.integral(), 0.045 + 0.036, 1e-15);
}

TEST(Pid, ResetForgetsState) {
  Pid pid({1.0, 1.0, 1.0}, 0.01);
  pid.update(1.0);
  pid.update(3.0);
  pid.reset();
  EXPECT_DOUBLE_EQ(pid.update(2.0), 2.0);
}

}  // namespace
}  // namespace windhover::control
