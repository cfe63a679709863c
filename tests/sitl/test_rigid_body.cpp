// The rigid body's derivative (10)-(15) with the payload mass and the wind disturbance
// (37)-(39) against values worked out by hand from the paper's equations, at an attitude and
// with body rates p, q, r all non-zero, so the gyroscopic terms q r (Iy - Iz) / Ix,
// p r (Iz - Ix) / Iy, p q (Ix - Iy) / Iz and the attitude coupling of the thrust are pinned
// independently of the controller (which inverts the same equations and would cancel a shared
// error).
#include "sitl/rigid_body.hpp"

#include <gtest/gtest.h>

namespace windhover::sitl {
namespace {

TEST(RigidBody, DerivativeWithRatesAttitudeWindAndPayloadMatchesTheHandCalculation) {
  const Airframe a;  // Table 1: l 0.232, b 3.13e-5, d 7.5e-7, Ix 6.228e-3, Iy 6.225e-3, Iz 1.121e-2
  State x;
  x.pos_m = {1.0, -2.0, 20.0};
  x.vel_mps = {0.5, -0.25, 0.125};
  x.att_rad = {0.1, -0.2, 0.7};
  x.rate_radps = {0.3, -0.4, 0.5};
  Forces f;
  f.u = {160000.0, 1000.0, -2000.0, 500.0};
  f.mass_kg = 0.6;
  f.dist_mps2 = {0.1, -0.2, 0.3};
  const StateDerivative d = derivative(x, f, a);
  // Xdd = -dist_x - sin(theta) cos(phi) b u1 / m; Ydd = -dist_y + sin(phi) b u1 / m;
  // Zdd = -dist_z - g + cos(theta) cos(phi) b u1 / m, with g = 9.81.
  EXPECT_NEAR(d.acc_mps2[0], 1.549942454606087, 1e-12);
  EXPECT_NEAR(d.acc_mps2[1], 1.0332762509455258, 1e-12);
  EXPECT_NEAR(d.acc_mps2[2], -1.9705783356221769, 1e-12);
  // (10)-(12): gyroscopic terms 0.16008349, 0.12004819, -3.2114e-5 plus the rotor torques.
  EXPECT_NEAR(d.ang_acc_radps2[0], 1.326043673731535, 1e-12);
  EXPECT_NEAR(d.ang_acc_radps2[1], -2.212995983935744, 1e-12);
  EXPECT_NEAR(d.ang_acc_radps2[2], 0.033420160570918823, 1e-12);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(d.vel_mps[i], x.vel_mps[i]);
    EXPECT_EQ(d.rate_radps[i], x.rate_radps[i]);
  }
}

TEST(RigidBody, GyroscopicTermsAloneWithoutRotorTorque) {
  const Airframe a;
  State x;
  x.rate_radps = {0.3, -0.4, 0.5};
  Forces f;
  f.mass_kg = 0.52;
  const StateDerivative d = derivative(x, f, a);
  EXPECT_NEAR(d.ang_acc_radps2[0], 0.1600834938985228, 1e-13);
  EXPECT_NEAR(d.ang_acc_radps2[1], 0.12004819277108433, 1e-13);
  EXPECT_NEAR(d.ang_acc_radps2[2], -3.2114183764500244e-05, 1e-16);
  EXPECT_NEAR(d.acc_mps2[2], -9.81, 1e-15);  // no thrust: free fall
}

}  // namespace
}  // namespace windhover::sitl
