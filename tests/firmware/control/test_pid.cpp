#include "firmware/control/pid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace windhover::control {
namespace {

TEST(Pid, ProportionalIntegralAndTheGivenRate) {
  Pid pid({2.0, 2.0, 0.9}, 0.01);
  EXPECT_DOUBLE_EQ(pid.update(5.0, 0.0), 10.0);  // Kp e, I_0 = 0
  // I_1 = 0.9 * 0.01 * 5; D = Kd * (r' - y') as given, never a difference of errors.
  EXPECT_NEAR(pid.update(4.0, -1.5), 2.0 * 4.0 + 0.045 - 3.0, 1e-12);
  EXPECT_NEAR(pid.integral(), 0.045 + 0.036, 1e-15);
  pid.update(4.0, 0.0, /*integrate=*/false);
  EXPECT_NEAR(pid.integral(), 0.045 + 0.036, 1e-15);
}

TEST(Pid, ResetForgetsTheIntegrator) {
  Pid pid({1.0, 1.0, 1.0}, 0.01);
  pid.update(1.0, 0.0);
  pid.update(3.0, 0.0);
  pid.reset();
  EXPECT_DOUBLE_EQ(pid.update(2.0, 0.0), 2.0);
}

TEST(ReferenceRate, UnfilteredIsTheBackwardDifferencePrimedOnTheFirstSample) {
  ReferenceRate d(0.0, 0.01);
  EXPECT_DOUBLE_EQ(d.update(5.0), 0.0);  // no kick from the initial reference
  EXPECT_NEAR(d.update(5.1), 10.0, 1e-9);
  d.reset();
  EXPECT_DOUBLE_EQ(d.update(7.0), 0.0);  // primed again
  EXPECT_NEAR(d.update(7.2), 20.0, 1e-9);
}

TEST(ReferenceRate, FilteredFollowsARampAndAttenuatesWhiteNoise) {
  const Real ts = 0.01, n = 2.0 * 3.141592653589793 * 20.0;
  ReferenceRate ramp(n, ts);
  Real r = 0.0;
  for (int k = 0; k < 200; ++k) r = ramp.update(0.3 * k * ts);
  EXPECT_NEAR(r, 0.3, 1e-9);  // a first-order filter of the exact rate: no bias on a ramp
  // White noise of sigma: the backward difference has sd sqrt(2) sigma / Ts; the filter of
  // N = 2 pi 20 Hz has less than half of it (N Ts / (1 + N Ts) = 0.56 of each step, smoothed).
  ReferenceRate raw(0.0, ts);
  ReferenceRate filt(n, ts);
  std::uint64_t state = 12345;
  auto uniform = [&]() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<Real>(static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0)) - 0.5;
  };
  Real s_raw = 0.0, s_filt = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const Real x = uniform();
    const Real a = raw.update(x), b = filt.update(x);
    s_raw += a * a;
    s_filt += b * b;
  }
  EXPECT_LT(std::sqrt(s_filt / s_raw), 0.5);
}

}  // namespace
}  // namespace windhover::control
