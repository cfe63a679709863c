// The attitude loop against a hand calculation of (10)-(12) solved for u2, u3, u4: first
// sample of each PID (Table 2 gains, Kp = Kd = 8; the setpoints' derivative is primed, so the
// D term is -Kd times the measured rate), with non-zero rates so each gyroscopic compensation
// term and each D term counts, and a yaw reference across +-pi that must take the short way
// round.
#include "firmware/control/attitude_controller.hpp"

#include <gtest/gtest.h>

namespace windhover::control {
namespace {

AttitudeState state(double roll, double pitch, double yaw, double p, double q, double r) {
  AttitudeState s;
  s.att_rad = {roll, pitch, yaw};
  s.rate_radps = {p, q, r};
  return s;
}

TEST(AttitudeController, EachCompensationTermMatchesTheHandCalculation) {
  // Table 1: l 0.232, b 3.13e-5, d 7.5e-7, Ix 6.228e-3, Iy 6.225e-3, Iz 1.121e-2.
  AttitudeController c(VehicleParams{}, CascadeGains{}, kTs_s);
  // Errors: roll 0.08, pitch -0.06, yaw 3.1 - (-3.1) = 6.2 -> wrapped to 6.2 - 2 pi.
  const TorqueCommand u = c.update({0.1, -0.05, 3.1}, state(0.02, 0.01, -3.1, 0.3, -0.4, 0.5));
  // u2 = (8 * 0.08 - 8 p - q r (Iy - Iz) / Ix) Ix / (l b): 548.9038 from the error,
  // -2058.3893 from the rate, -137.2976 from the gyroscopic term.
  EXPECT_NEAR(u.u2, -1646.7830781095072, 1e-9);
  // u3 = (8 * -0.06 - 8 q - p r (Iz - Ix) / Iy) Iy / (l b): -411.4796, +2743.1971, -102.9112.
  EXPECT_NEAR(u.u3, 2228.8063236752228, 1e-9);
  // u4 = (8 * (6.2 - 2 pi) - 8 r - p q (Ix - Iy) / Iz) Iz / d: -9946.7445, -59786.6667, +0.4800.
  EXPECT_NEAR(u.u4, -69732.93113048702, 1e-6);
}

TEST(AttitudeController, WithoutRatesOnlyTheErrorTermsRemain) {
  AttitudeController c(VehicleParams{}, CascadeGains{}, kTs_s);
  const TorqueCommand u = c.update({0.1, -0.05, 3.1}, state(0.02, 0.01, -3.1, 0.0, 0.0, 0.0));
  EXPECT_NEAR(u.u2, 548.903822848959, 1e-9);
  EXPECT_NEAR(u.u3, -411.4795637325107, 1e-9);
  EXPECT_NEAR(u.u4, -9946.744463820369, 1e-7);
}

TEST(AttitudeController, YawErrorAcrossPlusMinusPiTakesTheShortWayBothWays) {
  // 3.1 -> -3.1 is +0.0832 rad the short way (not -6.2); -3.1 -> 3.1 is -0.0832.
  AttitudeController up(VehicleParams{}, CascadeGains{}, kTs_s);
  AttitudeController down(VehicleParams{}, CascadeGains{}, kTs_s);
  const double u_up = up.update({0.0, 0.0, -3.1}, state(0.0, 0.0, 3.1, 0.0, 0.0, 0.0)).u4;
  const double u_down = down.update({0.0, 0.0, 3.1}, state(0.0, 0.0, -3.1, 0.0, 0.0, 0.0)).u4;
  EXPECT_NEAR(u_up, 9946.744463820369, 1e-7);
  EXPECT_NEAR(u_down, -9946.744463820369, 1e-7);
}

}  // namespace
}  // namespace windhover::control
