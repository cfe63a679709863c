#include "firmware/control/bumpless.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "firmware/control/attitude_controller.hpp"
#include "firmware/control/vehicle.hpp"

namespace windhover::control {
namespace {

// m_old (rZ + g) = m_new (rZ' + g): the collective of (18) does not move at the hand-over.
TEST(MassHandover, KeepsTheCollective) {
  const Real rz = 1.5;
  const Real m_old = 0.52;
  const Real m_new = 1.56;
  const math::Guarded<Real> h = handed_over_rz_mps2(rz, m_old, m_new);
  EXPECT_FALSE(h.intervened);
  EXPECT_NEAR(m_new * (h.value + kGravity_mps2), m_old * (rz + kGravity_mps2), 1e-12);
  // The same mass: nothing to hand over.
  EXPECT_DOUBLE_EQ(handed_over_rz_mps2(rz, m_old, m_old).value, rz);
}

TEST(MassHandover, GuardsTheDivisionByTheNewEstimate) {
  for (const Real m : {Real(0.0), Real(-0.0), Real(-1.0), std::numeric_limits<Real>::quiet_NaN()}) {
    const math::Guarded<Real> h = handed_over_rz_mps2(2.0, 0.52, m);
    EXPECT_TRUE(h.intervened) << m;
    EXPECT_DOUBLE_EQ(h.value, 2.0) << m;
  }
  EXPECT_FALSE(handed_over_rz_mps2(2.0, 0.52, std::numeric_limits<Real>::min()).intervened);
}

TEST(DTermRebase, TheRatesAreNotAveragedAcrossAGap) {
  // The measured side of the D term is the mean of this and the last sample's rates; after a
  // rebase the last one is from before the gap and is not used.
  AttitudeController c(VehicleParams{}, CascadeGains{}, kTs_s);
  AttitudeState s;
  s.rate_radps = {2.0, 0.0, 0.0};
  c.update({}, s);
  s.rate_radps = {0.4, 0.0, 0.0};
  c.rebase();
  c.update({}, s, false);
  EXPECT_NEAR(c.last_acc_cmd_radps2()[0], -CascadeGains{}.roll.kd * 0.4, 1e-12);
  s.rate_radps = {0.2, 0.0, 0.0};
  c.update({}, s, false);
  EXPECT_NEAR(c.last_acc_cmd_radps2()[0], -CascadeGains{}.roll.kd * 0.3, 1e-12);
  // The setpoints keep their memory: the step from the last one is its rate.
  c.update({0.01, 0.0, 0.0}, s, false);
  EXPECT_NEAR(c.last_acc_cmd_radps2()[0],
              CascadeGains{}.roll.kp * 0.01 + CascadeGains{}.roll.kd * (0.01 / kTs_s - 0.2), 1e-9);
}

}  // namespace
}  // namespace windhover::control
