// rotor_speed_to_cmd / cmd_to_rotor_speed: rounding, saturation, NaN and Inf, asymmetry at -8192.
#include "firmware/can/esc_scaling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using windhover::can::cmd_to_rotor_speed;
using windhover::can::rotor_speed_to_cmd;

namespace {
constexpr double kOmegaMax = 1000.0;  // [rad/s]
}

TEST(EscScaling, FullScaleAndZero) {
  auto g = rotor_speed_to_cmd(kOmegaMax, kOmegaMax);
  EXPECT_EQ(g.value, 8191);
  EXPECT_FALSE(g.intervened);
  g = rotor_speed_to_cmd(-kOmegaMax, kOmegaMax);
  EXPECT_EQ(g.value, -8191);
  EXPECT_FALSE(g.intervened);
  g = rotor_speed_to_cmd(0.0, kOmegaMax);
  EXPECT_EQ(g.value, 0);
  EXPECT_FALSE(g.intervened);
}

TEST(EscScaling, RoundsToNearestTiesAwayFromZero) {
  const double step = kOmegaMax / 8191.0;
  EXPECT_EQ(rotor_speed_to_cmd(0.49 * step, kOmegaMax).value, 0);
  EXPECT_EQ(rotor_speed_to_cmd(0.51 * step, kOmegaMax).value, 1);
  EXPECT_EQ(rotor_speed_to_cmd(-0.51 * step, kOmegaMax).value, -1);
  EXPECT_EQ(rotor_speed_to_cmd(100.0 * step, kOmegaMax).value, 100);
}

TEST(EscScaling, SaturatesAtInt14Limits) {
  const double step = kOmegaMax / 8191.0;
  auto g = rotor_speed_to_cmd(kOmegaMax + step, kOmegaMax);
  EXPECT_EQ(g.value, 8191);
  EXPECT_TRUE(g.intervened);
  g = rotor_speed_to_cmd(-8192.0 * step, kOmegaMax);  // exactly the negative limit
  EXPECT_EQ(g.value, -8192);
  EXPECT_FALSE(g.intervened);
  g = rotor_speed_to_cmd(-8193.0 * step, kOmegaMax);
  EXPECT_EQ(g.value, -8192);
  EXPECT_TRUE(g.intervened);
  g = rotor_speed_to_cmd(std::numeric_limits<double>::infinity(), kOmegaMax);
  EXPECT_EQ(g.value, 8191);
  EXPECT_TRUE(g.intervened);
  g = rotor_speed_to_cmd(-std::numeric_limits<double>::infinity(), kOmegaMax);
  EXPECT_EQ(g.value, -8192);
  EXPECT_TRUE(g.intervened);
}

TEST(EscScaling, NanAndBadOmegaMaxGiveZeroFlagged) {
  auto g = rotor_speed_to_cmd(std::numeric_limits<double>::quiet_NaN(), kOmegaMax);
  EXPECT_EQ(g.value, 0);
  EXPECT_TRUE(g.intervened);
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    g = rotor_speed_to_cmd(500.0, bad);
    EXPECT_EQ(g.value, 0);
    EXPECT_TRUE(g.intervened);
  }
}

TEST(EscScaling, DecodeAndRoundTrip) {
  EXPECT_DOUBLE_EQ(cmd_to_rotor_speed(8191, kOmegaMax), kOmegaMax);
  EXPECT_DOUBLE_EQ(cmd_to_rotor_speed(0, kOmegaMax), 0.0);
  EXPECT_DOUBLE_EQ(cmd_to_rotor_speed(-8191, kOmegaMax), -kOmegaMax);
  // -8192 lies one step beyond -omega_max (documented asymmetry of int14).
  EXPECT_LT(cmd_to_rotor_speed(-8192, kOmegaMax), -kOmegaMax);
  EXPECT_NEAR(cmd_to_rotor_speed(-8192, kOmegaMax), -kOmegaMax * 8192.0 / 8191.0, 1e-9);
  for (int c = -8192; c <= 8191; ++c) {
    const auto cmd = static_cast<std::int16_t>(c);
    const auto g = rotor_speed_to_cmd(cmd_to_rotor_speed(cmd, kOmegaMax), kOmegaMax);
    ASSERT_EQ(g.value, cmd);
    ASSERT_FALSE(g.intervened);
  }
}
