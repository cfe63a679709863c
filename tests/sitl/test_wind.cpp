// The wind model of section 4.3.1 against hand calculations: the log profile (40), the drag
// accelerations (41)-(43) at a given height and velocity, the step onset, the sine (44) at
// quarter periods, sigma of the 10 dB noise, and seed determinism.
#include "sitl/wind_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace windhover::sitl {
namespace {

WindParams calm_noise(WindProfile p) {
  WindParams w;
  w.profile = p;
  w.noise = false;
  return w;
}

State at(double z_m, double vx, double vy, double vz) {
  State x;
  x.pos_m = {0.0, 0.0, z_m};
  x.vel_mps = {vx, vy, vz};
  return x;
}

TEST(Wind, LogProfileAndDragOfEquations40To43) {
  PaperWind w(calm_noise(WindProfile::kStep));
  w.begin_period(5.0);  // after the 4 s onset: v_w(20) = 12 m/s
  EXPECT_DOUBLE_EQ(w.v20_now_mps(), 12.0);
  EXPECT_DOUBLE_EQ(w.speed_at_mps(20.0), 12.0);
  // (40): 12 log(10 / 1.5) / log(20 / 1.5)
  EXPECT_NEAR(w.speed_at_mps(10.0), 8.788838511456126, 1e-12);
  EXPECT_EQ(w.speed_at_mps(1.0), 0.0);  // below C the profile is cut to 0
  // (41)-(43) at Z = 20, velocity (1, -2, 0.5), m = 0.52: rho A Cd (v - 2 v_w)^2 / 2m with
  // rho 1.2, A 0.0186, Cd 1: (1 - 24)^2, (-2 - 24)^2 and, on Z, (0.5 - 12)^2.
  const auto d = w.disturbance_mps2(5.0, at(20.0, 1.0, -2.0, 0.5), 0.52);
  EXPECT_NEAR(d[0], 11.353153846153845, 1e-12);
  EXPECT_NEAR(d[1], 14.508, 1e-12);
  EXPECT_NEAR(d[2], 2.838288461538461, 1e-12);
}

TEST(Wind, NothingBeforeTheOnset) {
  PaperWind w(calm_noise(WindProfile::kStep));
  w.begin_period(3.99);
  EXPECT_EQ(w.v20_now_mps(), 0.0);
  const auto d = w.disturbance_mps2(3.99, at(20.0, 1.0, -2.0, 0.5), 0.52);
  for (double v : d) EXPECT_EQ(v, 0.0);
}

TEST(Wind, SineOfEquation44AtQuarterPeriods) {
  PaperWind w(calm_noise(WindProfile::kSine));
  const double t_and_v[][2] = {{4.0, 12.0}, {5.0, 18.0}, {6.0, 12.0}, {7.0, 6.0}, {8.0, 12.0}};
  for (const auto& tv : t_and_v) {
    w.begin_period(tv[0]);
    EXPECT_NEAR(w.v20_now_mps(), tv[1], 1e-12) << "t = " << tv[0];
  }
}

TEST(Wind, TenDecibelNoiseHasSigmaMeanOverRootTenAndRepeatsBySeed) {
  WindParams p;  // step, noise on, seed 1
  PaperWind a(p), b(p);
  p.seed = 2;
  PaperWind c(p);
  const int n = 20000;
  double sum = 0.0, sum_sq = 0.0;
  bool c_differs = false;
  for (int k = 0; k < n; ++k) {
    const double t = 4.0 + 0.01 * k;
    a.begin_period(t);
    b.begin_period(t);
    c.begin_period(t);
    EXPECT_EQ(a.v20_now_mps(), b.v20_now_mps());  // same seed, same wind
    c_differs = c_differs || c.v20_now_mps() != a.v20_now_mps();
    sum += a.v20_now_mps();
    sum_sq += a.v20_now_mps() * a.v20_now_mps();
  }
  EXPECT_TRUE(c_differs);
  const double mean = sum / n;
  const double sd = std::sqrt(sum_sq / n - mean * mean);
  const double sigma = 12.0 / std::sqrt(10.0);  // SNR 10 dB = mean^2 / sigma^2 = 10
  EXPECT_NEAR(mean, 12.0, 4.0 * sigma / std::sqrt(n));
  EXPECT_NEAR(sd, sigma, 0.03 * sigma);
}

}  // namespace
}  // namespace windhover::sitl
