#include "sitl/esc.hpp"

#include <gtest/gtest.h>


namespace windhover::sitl {
namespace {

TEST(EscBank, StoppedUntilFirstCommandThenFollows) {
  EscParams v;
  EscBank esc(v);
  for (double w : esc.output(0)) EXPECT_EQ(w, 0.0);
  esc.command({4096, 8191, -8192, 0}, 4, 1000);
  const auto w = esc.output(1000);
  EXPECT_NEAR(w[0], 4096.0 / 8191.0 * v.full_scale_radps, 1e-9);
  EXPECT_EQ(w[1], v.full_scale_radps);
  EXPECT_LT(w[2], -v.full_scale_radps);  // -8192 is one step beyond -omega_max
  EXPECT_EQ(w[3], 0.0);
}

TEST(EscBank, ForwardOnlyClampsReverseToZero) {
  EscParams v;
  v.reversible = false;
  EscBank esc(v);
  esc.command({-100, 100, -8192, 8191}, 4, 0);
  const auto w = esc.output(0);
  EXPECT_EQ(w[0], 0.0);
  EXPECT_GT(w[1], 0.0);
  EXPECT_EQ(w[2], 0.0);
}

TEST(EscBank, MotorsStopAtTheCommandTimeout) {
  EscParams v;
  EscBank esc(v);
  esc.command({5000, 5000, 5000, 5000}, 4, 1'000'000);
  EXPECT_GT(esc.output(1'000'000 + kEscTimeout_us - 1)[0], 0.0);
  EXPECT_FALSE(esc.timed_out());
  for (double w : esc.output(1'000'000 + kEscTimeout_us)) EXPECT_EQ(w, 0.0);
  EXPECT_TRUE(esc.timed_out());
  EXPECT_EQ(esc.timeouts(), 1u);
  static_cast<void>(esc.output(1'000'000 + 2 * kEscTimeout_us));
  EXPECT_EQ(esc.timeouts(), 1u);  // one timeout event, not one per poll
  esc.command({5000, 5000, 5000, 5000}, 4, 2'000'000);  // commands resume
  EXPECT_GT(esc.output(2'000'000)[0], 0.0);
}

TEST(EscBank, ShortCommandUpdatesOnlyThoseMotors) {
  EscParams v;
  EscBank esc(v);
  esc.command({1000, 1000, 1000, 1000}, 4, 0);
  esc.command({2000, 0, 0, 0}, 1, 10);
  const auto w = esc.output(10);
  EXPECT_NEAR(w[0], 2000.0 / 8191.0 * v.full_scale_radps, 1e-12);
  EXPECT_NEAR(w[1], 1000.0 / 8191.0 * v.full_scale_radps, 1e-12);
}

}  // namespace
}  // namespace windhover::sitl
