// Every component of the six references (25)-(30) at several times, against values computed
// from the paper's equations (Z0 = 20 m), not from the implementation.
#include <gtest/gtest.h>

#include "firmware/trajectory/trajectory.hpp"

namespace windhover::trajectory {
namespace {

struct Expected {
  Kind kind;
  double t_s;
  std::array<double, 3> xyz_m;
};

TEST(TrajectoryComponents, AllSixAtZeroTwoPointFiveSevenPointThreeAndFifteenSeconds) {
  const Expected kExpected[] = {
      {Kind::kLinear, 0.0, {1.0, 1.0, 25.0}},
      {Kind::kCircular, 0.0, {2.0, 1.0, 25.0}},
      {Kind::kHelical, 0.0, {1.0, 0.0, 20.0}},
      {Kind::kCyclicHelical, 0.0, {1.0, 0.0, 20.0}},
      {Kind::kLemniscate, 0.0, {1.0, 0.0, 20.0}},
      {Kind::kHelicalLemniscate, 0.0, {1.0, 0.0, 20.0}},
      {Kind::kLinear, 2.5, {1.5, 1.5, 25.0}},
      {Kind::kCircular, 2.5, {1.5403023058681398, 1.8414709848078965, 25.0}},
      {Kind::kHelical, 2.5, {-0.4161468365471424, 0.9092974268256817, 21.0}},
      {Kind::kCyclicHelical, 2.5, {-0.6536436208636119, -0.7568024953079282, 20.841470984807895}},
      {Kind::kLemniscate, 2.5, {0.31632264754418365, 0.2661763297460454, 20.0}},
      {Kind::kHelicalLemniscate, 2.5, {-0.22779826372270964, -0.20713637503841792, 20.25}},
      {Kind::kLinear, 7.3, {2.46, 2.46, 25.0}},
      {Kind::kCircular, 7.3, {0.024451352418917383, 1.2197836122251169, 25.0}},
      {Kind::kHelical, 7.3, {0.9033903275945588, -0.4288192113333959, 22.92}},
      {Kind::kCyclicHelical, 7.3, {0.6322281679828087, -0.7747822556106337, 20.219783612225118}},
      {Kind::kLemniscate, 7.3, {-0.9305963436311302, -0.204529825926736, 20.0}},
      {Kind::kHelicalLemniscate, 7.3, {0.7630721130970863, -0.32721998172880046, 20.73}},
      {Kind::kLinear, 15.0, {4.0, 4.0, 25.0}},
      {Kind::kCircular, 15.0, {1.9601702866503659, 0.7205845018010741, 25.0}},
      {Kind::kHelical, 15.0, {0.8438539587324921, -0.5365729180004349, 26.0}},
      {Kind::kCyclicHelical, 15.0, {0.424179007336997, -0.9055783620066239, 19.720584501801074}},
      {Kind::kLemniscate, 15.0, {0.890635669637593, -0.248857409345522, 20.0}},
      {Kind::kHelicalLemniscate, 15.0, {0.6552116479647733, -0.35156882585633215, 21.5}},
  };
  for (const Expected& e : kExpected) {
    const std::array<double, 3> r = reference_m(e.kind, e.t_s);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(r[i], e.xyz_m[i], 1e-12) << name(e.kind) << " t = " << e.t_s << " axis " << i;
    }
  }
}

}  // namespace
}  // namespace windhover::trajectory
