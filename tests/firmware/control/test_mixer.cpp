#include "firmware/control/mixer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace windhover::control {
namespace {

TEST(Mixer, InverseOfEquation9RoundTripsExactly) {
  // Squared speeds -> u by (9) -> squared speeds by the inverse.
  const std::array<double, 4> s = {41000.0, 39000.0, 43000.0, 40500.0};
  RotorSpeeds w{};
  for (std::size_t i = 0; i < 4; ++i) w[i] = std::sqrt(s[i]);
  const ControlVector u = control_from_rotor_speeds(w);
  EXPECT_NEAR(u[0], s[0] + s[1] + s[2] + s[3], 1e-6);
  EXPECT_NEAR(u[1], s[3] - s[1], 1e-6);
  EXPECT_NEAR(u[2], s[2] - s[0], 1e-6);
  EXPECT_NEAR(u[3], s[0] - s[1] + s[2] - s[3], 1e-6);
  const std::array<double, 4> back = squared_speeds_from_control(u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(back[i], s[i], 1e-6) << i;
}

TEST(Mixer, MixRealisesUWithinLimits) {
  VehicleParams v;
  const ControlVector u = {160000.0, 1500.0, -2500.0, 800.0};
  const MixerOutput m = mix(u, v);
  EXPECT_EQ(m.saturated_rotors, 0u);
  const ControlVector back = control_from_rotor_speeds(m.omega_radps);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(back[i], u[i], 1e-6) << i;
}

TEST(Mixer, ReversibleRotorsRealiseNegativeSquaredSpeeds) {
  VehicleParams v;
  v.reversible_rotors = true;
  const ControlVector u = {1000.0, 0.0, 9000.0, 0.0};  // s1 = (500 - 9000)/2 < 0
  const MixerOutput m = mix(u, v);
  EXPECT_LT(m.omega_radps[0], 0.0);
  const ControlVector back = control_from_rotor_speeds(m.omega_radps);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(back[i], u[i], 1e-6) << i;
}

TEST(Mixer, ForwardOnlyRotorsClampAtZeroAndCount) {
  VehicleParams v;
  v.reversible_rotors = false;
  const MixerOutput m = mix({1000.0, 0.0, 9000.0, 0.0}, v);
  EXPECT_EQ(m.omega_radps[0], 0.0);
  EXPECT_EQ(m.saturated_rotors, 1u);
}

TEST(Mixer, SaturatesAtSpeedLimit) {
  VehicleParams v;
  const double w_max = v.omega_max_radps;
  const MixerOutput at = mix({4.0 * w_max * w_max, 0.0, 0.0, 0.0}, v);
  EXPECT_EQ(at.saturated_rotors, 0u);
  for (double w : at.omega_radps) EXPECT_NEAR(w, w_max, 1e-9);
  const MixerOutput over = mix({4.0 * 1.01 * w_max * w_max, 0.0, 0.0, 0.0}, v);
  EXPECT_EQ(over.saturated_rotors, 4u);
  for (double w : over.omega_radps) EXPECT_EQ(w, w_max);
}

TEST(Mixer, NanInputStopsRotorsAndIsCounted) {
  VehicleParams v;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const MixerOutput m = mix({nan, 0.0, 0.0, 0.0}, v);
  EXPECT_EQ(m.saturated_rotors, 4u);
  for (double w : m.omega_radps) EXPECT_EQ(w, 0.0);
}

}  // namespace
}  // namespace windhover::control
