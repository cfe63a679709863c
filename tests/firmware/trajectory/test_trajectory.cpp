#include "firmware/trajectory/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace windhover::trajectory {
namespace {

TEST(Trajectory, InitialReferencesOfSection41) {
  // Linear starts at (1, 1, 25): initial error sqrt(1 + 1 + 25) from (0, 0, 20).
  const auto lin = reference_m(Kind::kLinear, 0.0);
  EXPECT_DOUBLE_EQ(lin[0], 1.0);
  EXPECT_DOUBLE_EQ(lin[1], 1.0);
  EXPECT_DOUBLE_EQ(lin[2], 25.0);
  // Helical and lemniscates start at (1, 0, 20): initial error 1.
  for (Kind k : {Kind::kHelical, Kind::kLemniscate, Kind::kHelicalLemniscate, Kind::kCyclicHelical}) {
    const auto r = reference_m(k, 0.0);
    EXPECT_DOUBLE_EQ(r[0], 1.0);
    EXPECT_DOUBLE_EQ(r[1], 0.0);
    EXPECT_DOUBLE_EQ(r[2], 20.0);
  }
  const auto circ = reference_m(Kind::kCircular, 0.0);
  EXPECT_DOUBLE_EQ(circ[0], 2.0);
  EXPECT_DOUBLE_EQ(circ[1], 1.0);
}

TEST(Trajectory, ShapesAtLaterTimes) {
  const auto h = reference_m(Kind::kHelical, 2.5);
  EXPECT_NEAR(h[0], std::cos(2.0), 1e-15);
  EXPECT_NEAR(h[2], 21.0, 1e-12);
  const auto l = reference_m(Kind::kHelicalLemniscate, 10.0);
  const double s = std::sin(8.0);
  EXPECT_NEAR(l[0], std::cos(8.0) / (1.0 + s * s), 1e-15);
  EXPECT_NEAR(l[2], 21.0, 1e-12);
  const auto c = reference_m(Kind::kCyclicHelical, 5.0);
  EXPECT_NEAR(c[2], 20.0 + std::sin(2.0), 1e-12);
}

TEST(Trajectory, NamesRoundTrip) {
  for (Kind k : kAllKinds) {
    const auto back = from_name(name(k));
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, k);
  }
  EXPECT_FALSE(from_name("spiral").has_value());
  EXPECT_FALSE(from_name("").has_value());
}

}  // namespace
}  // namespace windhover::trajectory
