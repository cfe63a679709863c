#include "sitl/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>


namespace windhover::sitl {
namespace {

RotorSpeeds hover_speeds(double mass_kg, const Airframe& v) {
  const double w = std::sqrt(mass_kg * kGravity_mps2 / (4.0 * v.thrust_coeff_Ns2));
  return {w, w, w, w};
}

TEST(Plant, HoverEquilibriumHoldsPosition) {
  CalmAir air;
  PlantConfig cfg;
  Plant plant(cfg, air);
  plant.set_rotor_speeds(hover_speeds(cfg.airframe.mass_kg, cfg.airframe));
  for (int k = 0; k < 1500; ++k) plant.step_period();
  const State& x = plant.state();
  EXPECT_NEAR(x.pos_m[2], 20.0, 1e-9);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(x.vel_mps[i], 0.0, 1e-9);
    EXPECT_NEAR(x.att_rad[i], 0.0, 1e-12);
  }
  EXPECT_NEAR(plant.sense().acc_mps2[2], 0.0, 1e-9);
}

TEST(Plant, HoverSpeedsForTripledMassWithinRotorLimit) {
  const Airframe v;
  const auto w = hover_speeds(3.0 * v.mass_kg, v);
  EXPECT_LT(w[0], 0.5 * v.esc.full_scale_radps);  // room to manoeuvre
  CalmAir air;
  PlantConfig cfg;
  cfg.payload = PayloadProfile::kStep;
  Plant plant(cfg, air);
  for (int k = 0; k < 400; ++k) plant.step_period();  // to t = 4 s with rotors stopped
  const State before = plant.state();
  plant.set_rotor_speeds(w);
  for (int k = 0; k < 100; ++k) plant.step_period();
  EXPECT_NEAR(plant.state().vel_mps[2], before.vel_mps[2], 1e-9);  // thrust = 3 m g
}

TEST(Plant, FreeFallWithRotorsStopped) {
  CalmAir air;
  PlantConfig cfg;
  Plant plant(cfg, air);
  EXPECT_NEAR(plant.sense().acc_mps2[2], -kGravity_mps2, 1e-12);
  for (int k = 0; k < 100; ++k) plant.step_period();  // 1 s
  const double t = plant.time_s();
  EXPECT_NEAR(t, 1.0, 1e-12);
  // RK4 integrates a constant acceleration exactly.
  EXPECT_NEAR(plant.state().pos_m[2], 20.0 - 0.5 * kGravity_mps2 * t * t, 1e-9);
  EXPECT_NEAR(plant.state().vel_mps[2], -kGravity_mps2 * t, 1e-9);
  EXPECT_NEAR(plant.sense().acc_mps2[2], -kGravity_mps2, 1e-9);
  EXPECT_NEAR(plant.state().pos_m[0], 0.0, 1e-15);
}

TEST(Plant, RollTorqueFromRotorDifferenceMatchesEquation10) {
  CalmAir air;
  PlantConfig cfg;
  Plant plant(cfg, air);
  const Airframe& v = cfg.airframe;
  const double w = 200.0;
  const double dw = 10.0;
  plant.set_rotor_speeds({w, w - dw, w, w + dw});  // u2 = Omega4^2 - Omega2^2 > 0
  plant.step_period();
  const double u2 = (w + dw) * (w + dw) - (w - dw) * (w - dw);
  const double expected_rate = v.arm_m * v.thrust_coeff_Ns2 / v.ixx_kgm2 * u2 * 0.01;
  EXPECT_NEAR(plant.state().rate_radps[0], expected_rate, 1e-9);
  EXPECT_GT(plant.state().att_rad[0], 0.0);  // positive roll, as section 2 says
}

TEST(Payload, ProfilesOfEquations34And35) {
  const double m = 0.52;
  EXPECT_EQ(total_mass_kg(PayloadProfile::kNone, m, 10.0), m);
  EXPECT_EQ(total_mass_kg(PayloadProfile::kStep, m, 3.99), m);
  EXPECT_EQ(total_mass_kg(PayloadProfile::kStep, m, 4.0), 3.0 * m);
  EXPECT_EQ(total_mass_kg(PayloadProfile::kSine, m, 3.99), m);
  EXPECT_NEAR(total_mass_kg(PayloadProfile::kSine, m, 4.0), 2.0 * m, 1e-12);
  EXPECT_NEAR(total_mass_kg(PayloadProfile::kSine, m, 6.0), m, 1e-12);         // sin(3 pi / 2)
  EXPECT_NEAR(total_mass_kg(PayloadProfile::kSine, m, 8.0), 2.0 * m, 1e-12);   // sin(2 pi)
  EXPECT_NEAR(total_mass_kg(PayloadProfile::kSine, m, 10.0), 3.0 * m, 1e-12);  // sin(5 pi / 2)
}

}  // namespace
}  // namespace windhover::sitl
