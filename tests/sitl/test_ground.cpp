#include "sitl/ground.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sitl/plant.hpp"

namespace windhover::sitl {
namespace {

TEST(Ground, FreeFallEndsOnTheGroundAtRest) {
  CalmAir air;
  PlantConfig cfg;
  cfg.initial.pos_m = {0.0, 0.0, 5.0};
  cfg.initial.vel_mps = {3.0, -2.0, 0.0};   // sliding when it lands
  cfg.initial.rate_radps = {0.5, -0.4, 1.0};  // and turning
  Plant plant(cfg, air);  // rotors stopped: a free fall
  double min_z = 1e9;
  for (int k = 0; k < 300; ++k) {
    plant.step_period();
    min_z = std::min(min_z, plant.state().pos_m[2]);
  }
  EXPECT_GE(min_z, 0.0);
  const GroundContact& g = plant.ground();
  ASSERT_TRUE(g.touched);
  // Free fall from 5 m: t = sqrt(2 h / g), vz = g t; the fall is integrated at 1 kHz.
  const double t_fall = std::sqrt(2.0 * 5.0 / kGravity_mps2);
  EXPECT_NEAR(g.first_contact_s, t_fall, 2e-3);
  EXPECT_NEAR(g.impact_speed_mps, std::hypot(3.0, 2.0, kGravity_mps2 * t_fall), 0.05);
  EXPECT_TRUE(g.contact);
  EXPECT_TRUE(g.landed);
  const State& x = plant.state();
  EXPECT_EQ(x.pos_m[2], 0.0);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(x.vel_mps[i], 0.0) << i;
    EXPECT_EQ(x.rate_radps[i], 0.0) << i;
  }
  // At rest on the ground the accelerometer reads no inertial acceleration: the ground's
  // reaction cancels the weight.
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(plant.sense().acc_mps2[i], 0.0, 1e-12) << i;
}

TEST(Ground, FrictionIsCoulombAgainstTheWeight) {
  // Sliding on the ground with no thrust: the speed falls by mu g per second.
  GroundParams p;
  Ground ground(p);
  State x;
  x.vel_mps = {1.0, 0.0, 0.0};
  const double h = 1e-3;
  for (int k = 0; k < 100; ++k) {
    const State before = x;
    x.vel_mps[2] -= kGravity_mps2 * h;  // gravity over one step
    x.pos_m[0] += h * x.vel_mps[0];
    ground.apply(before, k * h, h, x);
  }
  EXPECT_NEAR(x.vel_mps[0], 1.0 - p.friction_coeff * kGravity_mps2 * 0.1, 1e-9);
  EXPECT_TRUE(ground.contact().contact);
  EXPECT_FALSE(ground.contact().landed);  // still sliding
}

TEST(Ground, ThrustLiftsOffAndAFlightAboveNeverTouches) {
  CalmAir air;
  PlantConfig cfg;
  cfg.initial.pos_m = {0.0, 0.0, 0.0};
  Plant plant(cfg, air);
  EXPECT_TRUE(plant.ground().contact);  // starts on the ground
  EXPECT_NEAR(plant.sense().acc_mps2[2], 0.0, 1e-12);  // held up, not falling
  for (int k = 0; k < 10; ++k) plant.step_period();
  EXPECT_EQ(plant.state().pos_m[2], 0.0);
  const double w = std::sqrt(2.0 * cfg.airframe.mass_kg * kGravity_mps2 / (4.0 * cfg.airframe.thrust_coeff_Ns2));
  plant.set_rotor_speeds({w, w, w, w});  // twice the weight
  for (int k = 0; k < 100; ++k) plant.step_period();
  EXPECT_GT(plant.state().pos_m[2], 1.0);
  EXPECT_FALSE(plant.ground().contact);
  EXPECT_EQ(plant.ground().first_contact_s, 0.0);

  PlantConfig high;
  Plant flying(high, air);
  const double wh = std::sqrt(high.airframe.mass_kg * kGravity_mps2 / (4.0 * high.airframe.thrust_coeff_Ns2));
  flying.set_rotor_speeds({wh, wh, wh, wh});
  for (int k = 0; k < 100; ++k) flying.step_period();
  EXPECT_FALSE(flying.ground().touched);
  EXPECT_EQ(flying.ground().contact_steps, 0u);
}

}  // namespace
}  // namespace windhover::sitl
