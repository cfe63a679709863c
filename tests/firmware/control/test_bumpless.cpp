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

TEST(DTermRebase, ASetpointThatJumpedAcrossAGapGivesNoKick) {
  // Two loops fly the same setpoints up to a gap; after it the setpoint has jumped 0.2 rad.
  // Without the rebase its derivative enters the D term; with it the command is the P term
  // and the measured rate only.
  AttitudeController plain(VehicleParams{}, CascadeGains{}, kTs_s);
  AttitudeController rebased(VehicleParams{}, CascadeGains{}, kTs_s);
  AttitudeState s;
  s.rate_radps = {0.5, 0.0, 0.0};
  for (AttitudeController* c : {&plain, &rebased}) c->update({0.1, 0.0, 0.0}, s);
  rebased.rebase();
  plain.update({0.3, 0.0, 0.0}, s, false);
  rebased.update({0.3, 0.0, 0.0}, s, false);
  const CascadeGains g;
  const Real n = g.attitude_ref_rate_n_radps;
  // The setpoint's rate for a step of dr from rest (control/pid.hpp, ReferenceRate).
  const auto step_rate = [&](Real dr) { return n > 0.0 ? n * dr / (1.0 + n * kTs_s) : dr / kTs_s; };
  EXPECT_NEAR(rebased.last_acc_cmd_radps2()[0], g.roll.kp * 0.3 - g.roll.kd * 0.5, 1e-12);
  EXPECT_NEAR(plain.last_acc_cmd_radps2()[0] - rebased.last_acc_cmd_radps2()[0],
              g.roll.kd * step_rate(0.2), 1e-9);
  // The next setpoint is differenced again as usual.
  rebased.update({0.4, 0.0, 0.0}, s, false);
  EXPECT_NEAR(rebased.last_acc_cmd_radps2()[0],
              g.roll.kp * 0.4 + g.roll.kd * (step_rate(0.1) - 0.5), 1e-9);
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
}

}  // namespace
}  // namespace windhover::control
