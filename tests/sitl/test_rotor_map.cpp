// The firmware's mixer against the plant's own map of (9), axis by axis: the rotor speeds
// mix() chooses for a roll, pitch, yaw or collective demand must produce exactly that demand
// (sign and rotor order) through sitl::rotor_inputs, and accelerate the plant's rigid body
// about that axis only. Neither side is computed from the other, so a sign or rotor-order
// error in either fails here.
#include "sitl/rotor_map.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "firmware/control/mixer.hpp"
#include "sitl/rigid_body.hpp"

namespace windhover {
namespace {

constexpr double kHoverW = 40000.0;  // Omega^2 per rotor near hover [rad^2/s^2]
constexpr double kDemand = 2000.0;   // [rad^2/s^2]

struct Axis {
  const char* name;
  std::size_t index;  // u1..u4 -> 0..3
};
constexpr Axis kAxes[] = {{"collective", 0}, {"roll", 1}, {"pitch", 2}, {"yaw", 3}};

control::ControlVector demand(std::size_t axis, double amount) {
  control::ControlVector u = {4.0 * kHoverW, 0.0, 0.0, 0.0};
  u[axis] += amount;
  return u;
}

TEST(MixerAgainstPlant, EachAxisDemandComesBackThroughThePlantsMap) {
  const control::VehicleParams belief;
  for (const Axis& a : kAxes) {
    for (double sign : {1.0, -1.0}) {
      const control::ControlVector u = demand(a.index, sign * kDemand);
      const control::MixerOutput m = control::mix(u, belief);
      ASSERT_EQ(m.saturated_rotors, 0u) << a.name;
      const sitl::RotorInputs back = sitl::rotor_inputs(m.omega_radps);
      for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_NEAR(back[i], u[i], 1e-6) << a.name << " sign " << sign << " u" << i + 1;
      }
    }
  }
}

TEST(MixerAgainstPlant, RotorOrderOfEachAxisIsThePlantsNumbering) {
  // Which rotors speed up, in the plant's numbering (sitl/rotor_map.hpp): roll 4 against 2,
  // pitch 3 against 1, yaw 1 and 3 against 2 and 4, collective all four.
  const control::VehicleParams belief;
  const auto w = [&](std::size_t axis) { return control::mix(demand(axis, kDemand), belief).omega_radps; };
  const double hover = std::sqrt(kHoverW);
  const auto roll = w(1);
  EXPECT_GT(roll[3], hover);
  EXPECT_LT(roll[1], hover);
  EXPECT_DOUBLE_EQ(roll[0], hover);
  EXPECT_DOUBLE_EQ(roll[2], hover);
  const auto pitch = w(2);
  EXPECT_GT(pitch[2], hover);
  EXPECT_LT(pitch[0], hover);
  EXPECT_DOUBLE_EQ(pitch[1], hover);
  EXPECT_DOUBLE_EQ(pitch[3], hover);
  const auto yaw = w(3);
  EXPECT_GT(yaw[0], hover);
  EXPECT_GT(yaw[2], hover);
  EXPECT_LT(yaw[1], hover);
  EXPECT_LT(yaw[3], hover);
  const auto collective = w(0);
  for (double x : collective) EXPECT_GT(x, hover);
}

TEST(MixerAgainstPlant, EachAxisDemandAcceleratesThePlantAboutThatAxisOnly) {
  const control::VehicleParams belief;
  const sitl::Airframe plant;
  sitl::State at_rest;
  at_rest.pos_m = {0.0, 0.0, 20.0};
  for (const Axis& a : kAxes) {
    sitl::Forces f;
    f.mass_kg = plant.mass_kg;
    f.u = sitl::rotor_inputs(control::mix(demand(a.index, kDemand), belief).omega_radps);
    sitl::Forces hover_only = f;
    hover_only.u = sitl::rotor_inputs(control::mix(demand(a.index, 0.0), belief).omega_radps);
    const sitl::StateDerivative d = sitl::derivative(at_rest, f, plant);
    const sitl::StateDerivative d0 = sitl::derivative(at_rest, hover_only, plant);
    for (std::size_t i = 0; i < 3; ++i) {
      const double extra = d.ang_acc_radps2[i] - d0.ang_acc_radps2[i];
      if (a.index == i + 1) {
        EXPECT_GT(extra, 1e-3) << a.name;  // positive demand, positive acceleration
      } else {
        EXPECT_NEAR(extra, 0.0, 1e-9) << a.name << " leaks into axis " << i;
      }
    }
    const double climb = d.acc_mps2[2] - d0.acc_mps2[2];
    if (a.index == 0) {
      EXPECT_GT(climb, 1e-3);
    } else {
      EXPECT_NEAR(climb, 0.0, 1e-9) << a.name;
    }
  }
}

}  // namespace
}  // namespace windhover
