#include "firmware/control/bumpless.hpp"

#include <gtest/gtest.h>

#include <limits>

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

TEST(DTermRebase, PreviousPositionIsExactForConstantAcceleration) {
  // p(t) = p0 + v0 t + a t^2 / 2 sampled at t = 1 s and, one period earlier, at t - Ts.
  const Real p0 = 2.0, v0 = -0.5, a = 3.0, t = 1.0, ts = kTs_s;
  const auto p = [&](Real tt) { return p0 + v0 * tt + Real(0.5) * a * tt * tt; };
  const Real v = v0 + a * t;
  EXPECT_NEAR(previous_position_m(p(t), v, a, ts), p(t - ts), 1e-12);
  // At rest it is the position itself.
  EXPECT_DOUBLE_EQ(previous_position_m(4.0, 0.0, 0.0, ts), 4.0);
}

}  // namespace
}  // namespace windhover::control
