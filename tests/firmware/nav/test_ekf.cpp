// The onboard EKF (firmware/nav/ekf.*) against the truth of truth.hpp: consistency (NEES over
// 20 seeds), convergence from a 30 deg attitude error, bias estimates, dead reckoning through a
// 5 s GNSS outage, the delayed horizon against fusing late GNSS as current, gates, refusals and
// health flags. Every run is seeded; the numbers quoted in docs/estimator.md are the lines
// these tests print ("[ measured ]"):
//   build/bin/windhover_nav_tests --gtest_filter='NavEkf*'
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

#include "firmware/nav/ekf.hpp"
#include "tests/firmware/nav/nav_sim.hpp"
#include "tests/firmware/nav/truth.hpp"

namespace windhover::nav::test {
namespace {

constexpr int kSeeds = 20;
constexpr double kDeg = M_PI / 180.0;

// The truth itself: its exact IMU integrals, integrated back with an independent strapdown
// (Eigen quaternions, 100 Hz, R_k+1 = R_k exp(dangle), v_k+1 = v_k + R_k dvel + g dt: the plant's
// convention), land on the analytic trajectory. Without this a filter test could pass on an
// inconsistent truth.
TEST(NavTruth, ImuIntegralsIntegrateBackToTheTrajectory) {
  Kinematics k = kinematics(0);
  Eigen::Quaterniond q = k.att;
  Eigen::Vector3d v = k.vel, p = k.pos;
  for (int i = 0; i < 6000; ++i) {
    const ImuIntegrals m = exact_imu(i * kPeriod_s);
    const Eigen::Vector3d dv_w = q * m.dvel - Eigen::Vector3d(0, 0, kG * kPeriod_s);
    p += v * kPeriod_s + 0.5 * dv_w * kPeriod_s;
    v += dv_w;
    q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(m.dangle.norm(), m.dangle.normalized()))).normalized();
  }
  k = kinematics(60);
  const double att = Eigen::AngleAxisd(q.conjugate() * k.att).angle();
  std::printf("[ measured ] strapdown on the exact IMU over 60 s: |dp| %.3g m, |dv| %.3g m/s, att %.3g deg\n",
              (p - k.pos).norm(), (v - k.vel).norm(), att / kDeg);
  EXPECT_LT(att, 0.05 * kDeg);
  EXPECT_LT((v - k.vel).norm(), 0.05);
  EXPECT_LT((p - k.pos).norm(), 1.0);
}

// The filter's nominal propagation on noise-free IMU data, no measurement: dead reckoning from
// the true initial state stays on the truth (the position's constant-acceleration step is all
// that is left).
TEST(NavEkf, DeadReckonsExactImu) {
  Ekf ekf;
  EkfInit init;
  const Kinematics k0 = kinematics(0);
  init.att = to_quat(k0.att);
  init.vel_mps = to_vec3(k0.vel);
  init.pos_m = to_vec3(k0.pos);
  ASSERT_TRUE(ekf.init(EkfConfig{}, init));
  for (int i = 0; i < 1000; ++i) {
    const ImuIntegrals m = exact_imu(i * kPeriod_s);
    ASSERT_TRUE(ekf.predict(ImuDelta{static_cast<std::uint64_t>(i + 1) * 10'000u, kPeriod_s,
                                     to_vec3(m.dangle), to_vec3(m.dvel)}));
  }
  const Kinematics k = kinematics(10);
  const NavState& s = ekf.state();
  const double dp = (k.pos - to_eigen(s.pos_m)).norm();
  const double da = attitude_error(s.att, k.att).norm();
  std::printf("[ measured ] dead reckoning on the exact IMU, 10 s: |dp| %.3g m, att %.3g deg\n", dp, da / kDeg);
  EXPECT_LT(dp, 0.05);
  EXPECT_LT(da, 0.01 * kDeg);
  // The output is the current time (horizon 12 periods behind).
  EXPECT_EQ(s.time_us, 10'000'000u);
  EXPECT_EQ(ekf.horizon_time_us(), 10'000'000u - 120'000u);
}

// NEES of the 16 error states on the horizon, 20 seeds x 60 s. A consistent filter keeps the
// 20-seed mean NEES within the two-sided 95 % bounds of chi2(20*16)/20 about 95 % of the time,
// and each run's NEES within those of chi2(16) about 95 % of the time.
struct NeesStats {
  double mean = 0, f_mean = 0, f_single = 0, worst_seed = 0, above = 0, below = 0;
};
NeesStats nees_over_seeds(Profile profile, const char* name) {
  std::vector<SimResult> runs;
  for (int s = 0; s < kSeeds; ++s) {
    SimSpec spec;
    spec.seed = 1000 + static_cast<std::uint64_t>(s);
    spec.profile = profile;
    spec.record_nees = true;
    runs.push_back(simulate(spec));
    EXPECT_FALSE(runs.back().steps.empty());
    if (runs.back().steps.empty()) return {};
  }
  const double n = kStates;
  const double lo1 = chi2_quantile(n, -kZ975), hi1 = chi2_quantile(n, kZ975);
  const double loN = chi2_quantile(n * kSeeds, -kZ975) / kSeeds, hiN = chi2_quantile(n * kSeeds, kZ975) / kSeeds;
  const std::size_t steps = runs[0].steps.size();
  std::size_t inside_mean = 0, inside_single = 0, single_total = 0, above = 0, below = 0;
  NeesStats r;
  std::vector<double> seed_fraction(kSeeds, 0);
  for (std::size_t i = 0; i < steps; ++i) {
    double m = 0;
    for (int s = 0; s < kSeeds; ++s) {
      const double v = runs[static_cast<std::size_t>(s)].steps[i].nees;
      m += v / kSeeds;
      const bool in = v >= lo1 && v <= hi1;
      inside_single += in ? 1 : 0;
      seed_fraction[static_cast<std::size_t>(s)] += in ? 1.0 / static_cast<double>(steps) : 0.0;
      ++single_total;
    }
    r.mean += m / static_cast<double>(steps);
    if (m >= loN && m <= hiN) ++inside_mean;
    if (m > hiN) ++above;
    if (m < loN) ++below;
  }
  r.f_mean = static_cast<double>(inside_mean) / static_cast<double>(steps);
  r.f_single = static_cast<double>(inside_single) / static_cast<double>(single_total);
  r.worst_seed = *std::min_element(seed_fraction.begin(), seed_fraction.end());
  r.above = static_cast<double>(above) / static_cast<double>(steps);
  r.below = static_cast<double>(below) / static_cast<double>(steps);
  std::printf("[ measured ] NEES (16 states), %d seeds x 60 s, %s profile: time-average of the seed-mean %.2f "
              "(ideal 16); seed-mean inside [%.2f, %.2f] at %.1f %% of %zu steps (above %.1f %%, below %.1f %%); "
              "single-run NEES inside [%.2f, %.2f] at %.1f %% of seed-steps; worst seed %.1f %%\n",
              kSeeds, name, r.mean, loN, hiN, 100 * r.f_mean, steps, 100 * r.above, 100 * r.below, lo1, hi1,
              100 * r.f_single, 100 * r.worst_seed);
  return r;
}

// GNSS (5 Hz, 120 ms late) + baro (50 Hz) + magnetometer (100 Hz).
TEST(NavEkf, NeesWithinChiSquareBoundsOver20Seeds) {
  const NeesStats r = nees_over_seeds(Profile::gnss, "gnss");
  EXPECT_GT(r.f_single, 0.90);
  EXPECT_GT(r.f_mean, 0.80);
  EXPECT_GT(r.mean, 0.75 * kStates);
  EXPECT_LT(r.mean, 1.25 * kStates);
}

// Motion capture (100 Hz pose, 10 ms late) + baro + magnetometer: the same bounds.
TEST(NavEkf, NeesWithinChiSquareBoundsOver20SeedsWithMocap) {
  const NeesStats r = nees_over_seeds(Profile::mocap, "mocap");
  EXPECT_GT(r.f_single, 0.90);
  EXPECT_GT(r.f_mean, 0.80);
  EXPECT_GT(r.mean, 0.75 * kStates);
  EXPECT_LT(r.mean, 1.25 * kStates);
}

// 30 deg initial attitude error about a skew axis (the filter told sigma = 30 deg), gnss
// profile: every seed's attitude error falls below 2 deg and stays there.
TEST(NavEkf, ConvergesFrom30DegAttitudeError) {
  double worst_final = 0, worst_time_2deg = 0;
  for (int s = 0; s < kSeeds; ++s) {
    SimSpec spec;
    spec.seed = 2000 + static_cast<std::uint64_t>(s);
    spec.duration_s = 30;
    spec.init_att_error = 30 * kDeg * Eigen::Vector3d(1, -1, 1).normalized();
    const SimResult r = simulate(spec);
    ASSERT_FALSE(r.steps.empty());
    double last_above = 0, max_after_20 = 0;
    for (const StepRecord& st : r.steps) {
      if (st.att_err.norm() > 2 * kDeg) last_above = st.t_s;
      if (st.t_s >= 20) max_after_20 = std::max(max_after_20, st.att_err.norm());
    }
    worst_time_2deg = std::max(worst_time_2deg, last_above);
    worst_final = std::max(worst_final, max_after_20);
    EXPECT_LT(max_after_20, 2 * kDeg) << "seed " << spec.seed;
  }
  std::printf("[ measured ] from 30 deg attitude error, %d seeds (gnss profile): attitude error below 2 deg "
              "for good after %.2f s at worst; largest error after 20 s %.3f deg\n",
              kSeeds, worst_time_2deg, worst_final / kDeg);
  EXPECT_LT(worst_time_2deg, 20.0);
}

// The same from the motion-capture profile (100 Hz pose, 10 ms late): attitude observed directly.
TEST(NavEkf, ConvergesFrom30DegAttitudeErrorWithMocap) {
  SimSpec spec;
  spec.seed = 2100;
  spec.duration_s = 10;
  spec.profile = Profile::mocap;
  spec.init_att_error = 30 * kDeg * Eigen::Vector3d(1, -1, 1).normalized();
  const SimResult r = simulate(spec);
  ASSERT_FALSE(r.steps.empty());
  double last_above = 0, rms_pos = 0, rms_att = 0;
  int n = 0;
  for (const StepRecord& st : r.steps) {
    if (st.att_err.norm() > 1 * kDeg) last_above = st.t_s;
    if (st.t_s >= 5) {
      rms_pos += st.pos_err.squaredNorm();
      rms_att += st.att_err.squaredNorm();
      ++n;
    }
  }
  rms_pos = std::sqrt(rms_pos / n);
  rms_att = std::sqrt(rms_att / n);
  std::printf("[ measured ] mocap profile from 30 deg: below 1 deg for good after %.2f s; 5-10 s RMS "
              "position %.2f mm, attitude %.3f deg\n", last_above, 1000 * rms_pos, rms_att / kDeg);
  EXPECT_LT(last_above, 2.0);
  EXPECT_LT(rms_pos, 0.01);
  EXPECT_LT(rms_att, 0.5 * kDeg);
}

// Gyro and accelerometer biases (0.5-1 deg/s, 0.1-0.2 m/s^2) after 60 s, in every seed: the
// error within 3.5 sigma of the filter's own, and the sigma a small part of the turn-on one. How
// close the estimate comes is bounded by how fast the bias itself moves: with the ADIS16448's
// accelerometer random walk (6e-3 m/s^3/sqrt(Hz)) the true bias wanders by 0.046 m/s^2 (1 sigma)
// a minute, a sixth of |b_a|; with a tenth of that walk the estimate comes within 10 % of it.
struct BiasResult {
  double g_rel = 0, a_rel = 0, g_sigmas = 0, a_sigmas = 0, g_sigma_ratio = 0, a_sigma_ratio = 0;
};
BiasResult bias_run(double accel_walk) {
  BiasResult w;
  const Eigen::Vector3d bg(0.8 * kDeg, -0.5 * kDeg, 1.0 * kDeg), ba(0.15, -0.1, 0.2);
  TruthNoise noise;
  noise.accel_walk = accel_walk;
  for (int s = 0; s < kSeeds; ++s) {
    SimSpec spec;
    spec.seed = 3000 + static_cast<std::uint64_t>(s);
    spec.fixed_biases = true;
    spec.gyro_bias = bg;
    spec.accel_bias = ba;
    const SimResult r = simulate(spec, noise);
    EXPECT_FALSE(r.steps.empty());
    if (r.steps.empty()) return w;
    const StepRecord& last = r.steps.back();
    const StepRecord& first = r.steps.front();
    w.g_rel = std::max(w.g_rel, last.gyro_bias_err.norm() / bg.norm());
    w.a_rel = std::max(w.a_rel, last.accel_bias_err.norm() / ba.norm());
    w.g_sigmas = std::max(w.g_sigmas, last.gyro_bias_err.cwiseQuotient(last.gyro_bias_sigma).cwiseAbs().maxCoeff());
    w.a_sigmas = std::max(w.a_sigmas, last.accel_bias_err.cwiseQuotient(last.accel_bias_sigma).cwiseAbs().maxCoeff());
    w.g_sigma_ratio = std::max(w.g_sigma_ratio, last.gyro_bias_sigma.maxCoeff() / first.gyro_bias_sigma.maxCoeff());
    w.a_sigma_ratio = std::max(w.a_sigma_ratio, last.accel_bias_sigma.maxCoeff() / first.accel_bias_sigma.maxCoeff());
  }
  std::printf("[ measured ] biases after 60 s, %d seeds, accel walk %.1e m/s^3/rtHz: gyro error at most %.1f %% "
              "of |b_g| (%.2f sigma, sigma %.1f %% of the initial), accel error at most %.1f %% of |b_a| "
              "(%.2f sigma, sigma %.1f %% of the initial)\n",
              kSeeds, accel_walk, 100 * w.g_rel, w.g_sigmas, 100 * w.g_sigma_ratio, 100 * w.a_rel, w.a_sigmas,
              100 * w.a_sigma_ratio);
  return w;
}

TEST(NavEkf, BiasEstimatesConverge) {
  const BiasResult w = bias_run(6e-3);
  EXPECT_LT(w.g_rel, 0.1);
  EXPECT_LT(w.g_sigmas, 3.5);
  EXPECT_LT(w.a_sigmas, 3.5);
  EXPECT_LT(w.g_sigma_ratio, 0.2);
  EXPECT_LT(w.a_sigma_ratio, 0.5);
  const BiasResult slow = bias_run(6e-4);
  EXPECT_LT(slow.a_rel, 0.1);
  EXPECT_LT(slow.a_sigmas, 3.5);
}

// GNSS lost for 5 s (40-45 s; baro and magnetometer stay): the horizontal position error grows
// by less than 1.5 m in every seed, within the filter's own 3 sigma, and the position-timeout
// flag rises during the outage and falls after it.
TEST(NavEkf, GnssOutageDrift) {
  double worst_growth = 0, worst_sigmas = 0;
  bool flagged_every_seed = true, cleared_every_seed = true;
  for (int s = 0; s < kSeeds; ++s) {
    SimSpec spec;
    spec.seed = 4000 + static_cast<std::uint64_t>(s);
    spec.duration_s = 50;
    spec.outage_from_s = 40;
    spec.outage_to_s = 45;
    const SimResult r = simulate(spec);
    ASSERT_FALSE(r.steps.empty());
    double before = 0, at_end = 0, sigma_end = 0;
    bool flagged = false;
    for (const StepRecord& st : r.steps) {
      const double e = st.pos_err.head<2>().norm();
      if (std::abs(st.t_s - 40.0) < 1e-9) before = e;
      // The last instant before the first post-outage GNSS sample (ToV 45 s) is fused.
      if (std::abs(st.t_s - 45.11) < 1e-9) {
        at_end = e;
        sigma_end = st.pos_sigma.head<2>().norm();
      }
      if (st.t_s > 40 && st.t_s < 45.2 && (st.health & kPositionTimeout) != 0) flagged = true;
    }
    flagged_every_seed = flagged_every_seed && flagged;
    cleared_every_seed = cleared_every_seed && (r.steps.back().health & kPositionTimeout) == 0;
    worst_growth = std::max(worst_growth, at_end - before);
    worst_sigmas = std::max(worst_sigmas, at_end / sigma_end);
  }
  std::printf("[ measured ] 5 s GNSS outage, %d seeds: horizontal error grows by %.3f m at worst; "
              "error / filter sigma at the end %.2f at worst\n", kSeeds, worst_growth, worst_sigmas);
  EXPECT_LT(worst_growth, 1.5);
  EXPECT_LT(worst_sigmas, 3.0);
  EXPECT_TRUE(flagged_every_seed);
  EXPECT_TRUE(cleared_every_seed);
}

// GNSS 120 ms late, fused at its time of validity on the delayed horizon, against the same
// samples fused on arrival as if current: the output's position RMS (10-60 s, 20 seeds) is at
// least 1.25 times worse without the compensation.
TEST(NavEkf, FusingLateGnssWithoutDelayCompensationIsWorse) {
  double sq_on = 0, sq_off = 0;
  int n = 0;
  std::uint32_t rejected_off = 0, rejected_on = 0;
  for (int s = 0; s < kSeeds; ++s) {
    SimSpec spec;
    spec.seed = 5000 + static_cast<std::uint64_t>(s);
    const SimResult on = simulate(spec);
    spec.delay_compensation = false;
    const SimResult off = simulate(spec);
    ASSERT_EQ(on.steps.size(), off.steps.size());
    for (std::size_t i = 0; i < on.steps.size(); ++i) {
      if (on.steps[i].t_s < 10) continue;
      sq_on += on.steps[i].pos_err.squaredNorm();
      sq_off += off.steps[i].pos_err.squaredNorm();
      ++n;
    }
    rejected_on += on.counters.sensor[0].rejected_gate;
    rejected_off += off.counters.sensor[0].rejected_gate;
  }
  const double rms_on = std::sqrt(sq_on / n), rms_off = std::sqrt(sq_off / n);
  std::printf("[ measured ] GNSS 120 ms late, %d seeds, 10-60 s: position RMS %.3f m on the delayed horizon, "
              "%.3f m fused as current (ratio %.2f); GNSS gate rejections %u vs %u\n",
              kSeeds, rms_on, rms_off, rms_off / rms_on, rejected_on, rejected_off);
  EXPECT_GT(rms_off / rms_on, 1.25);
}

// The split around the command: predict_output() gives the present's state from one nominal
// step, the same bits the full update() replays when nothing was fused in between; and a
// flight that commands from predict_output()'s state and runs update() after the period's
// measurements tracks as well as one that runs predict() first (within 5 % of its RMS).
TEST(NavEkf, SplitAroundTheCommand) {
  Ekf ekf;
  EkfInit init;
  const Kinematics k0 = kinematics(0);
  init.att = to_quat(k0.att);
  init.vel_mps = to_vec3(k0.vel);
  init.pos_m = to_vec3(k0.pos);
  ASSERT_TRUE(ekf.init(EkfConfig{}, init));
  Truth truth(21, TruthNoise{});
  int same = 0;
  for (int k = 1; k <= 300; ++k) {
    const ImuIntegrals m = truth.imu((k - 1) * kPeriod_s);
    const auto t_us = static_cast<std::uint64_t>(k) * 10'000u;
    ASSERT_TRUE(ekf.predict_output(ImuDelta{t_us, kPeriod_s, to_vec3(m.dangle), to_vec3(m.dvel)}));
    const NavState before = ekf.state();
    const std::uint32_t fused_before = ekf.counters().sensor[3].fused;
    ekf.update();
    if (ekf.counters().sensor[3].fused == fused_before) {  // nothing fused in update()
      EXPECT_EQ(before.pos_m, ekf.state().pos_m) << k;
      EXPECT_EQ(before.vel_mps, ekf.state().vel_mps) << k;
      EXPECT_EQ(before.att, ekf.state().att) << k;
      ++same;
    }
    if (k <= 150) ekf.fuse_mag(MagSample{t_us, to_vec3(truth.mag(kinematics(k * kPeriod_s)))});
  }
  EXPECT_GE(same, 150);
  double sq_split = 0, sq_whole = 0;
  int n = 0;
  for (int s = 0; s < 5; ++s) {
    SimSpec spec;
    spec.seed = 6000 + static_cast<std::uint64_t>(s);
    spec.duration_s = 30;
    const SimResult whole = simulate(spec);
    spec.split = true;
    const SimResult split = simulate(spec);
    ASSERT_EQ(whole.steps.size(), split.steps.size());
    for (std::size_t i = 0; i < whole.steps.size(); ++i) {
      if (whole.steps[i].t_s < 10) continue;
      sq_whole += whole.steps[i].pos_err.squaredNorm();
      sq_split += split.steps[i].pos_err.squaredNorm();
      ++n;
    }
  }
  const double rms_whole = std::sqrt(sq_whole / n), rms_split = std::sqrt(sq_split / n);
  std::printf("[ measured ] split around the command, 5 seeds x 30 s: output position RMS %.4f m "
              "(predict first) vs %.4f m (command from predict_output)\n", rms_whole, rms_split);
  EXPECT_LT(std::abs(rms_split - rms_whole), 0.05 * rms_whole);
}

// Faults of the new sensors from 30 s: a 5 m baro step, 0.3 gauss of magnetic interference
// (about 35 deg of heading if it were believed). The gates refuse the faulty sensor, its
// rejecting flag rises within 0.5 s, and the fault never enters the estimate: the vertical error
// stays under 1 m, the attitude error under 2 deg. Losing the sensor's information costs what it
// costs (the RMS ratios against the clean run are printed, not bounded).
TEST(NavEkf, SensorFaultsAreGatedAndFlagged) {
  struct Case {
    const char* name;
    double baro_step_m;
    Eigen::Vector3d mag_offset;
    std::uint32_t flag;
  };
  const Case cases[] = {{"baro step 5 m", 5.0, Eigen::Vector3d::Zero(), kRejectingBaro},
                        {"magnetic interference 0.3 gauss", 0.0, Eigen::Vector3d(0.3, 0.0, 0.0), kRejectingMag}};
  for (const Case& c : cases) {
    SimSpec spec;
    spec.seed = 7000;
    const SimResult clean = simulate(spec);
    spec.fault_from_s = 30;
    spec.baro_step_m = c.baro_step_m;
    spec.mag_offset = c.mag_offset;
    const SimResult faulty = simulate(spec);
    ASSERT_EQ(clean.steps.size(), faulty.steps.size());
    double first_flag = -1, sq_pos_clean = 0, sq_pos_fault = 0, sq_att_clean = 0, sq_att_fault = 0;
    double max_z = 0, max_att = 0;
    int n = 0;
    for (std::size_t i = 0; i < faulty.steps.size(); ++i) {
      const StepRecord& f = faulty.steps[i];
      if (f.t_s < 30) {
        EXPECT_EQ(f.health & c.flag, 0u) << c.name << " at " << f.t_s;
        continue;
      }
      if (first_flag < 0 && (f.health & c.flag) != 0) first_flag = f.t_s;
      max_z = std::max(max_z, std::abs(f.pos_err.z()));
      max_att = std::max(max_att, f.att_err.norm());
      sq_pos_clean += clean.steps[i].pos_err.squaredNorm();
      sq_pos_fault += f.pos_err.squaredNorm();
      sq_att_clean += clean.steps[i].att_err.squaredNorm();
      sq_att_fault += f.att_err.squaredNorm();
      ++n;
    }
    const double pos_ratio = std::sqrt(sq_pos_fault / sq_pos_clean), att_ratio = std::sqrt(sq_att_fault / sq_att_clean);
    std::printf("[ measured ] %s from 30 s: flag after %.2f s; 30-60 s max vertical error %.3f m, max attitude "
                "error %.3f deg; RMS against the clean run: position x%.3f, attitude x%.3f; rejections %u baro, "
                "%u mag\n", c.name, first_flag - 30, max_z, max_att / kDeg, pos_ratio, att_ratio,
                faulty.counters.sensor[2].rejected_gate, faulty.counters.sensor[3].rejected_gate);
    EXPECT_GE(first_flag, 30.0) << c.name;
    EXPECT_LT(first_flag, 30.5) << c.name;
    EXPECT_LT(max_z, 1.0) << c.name;
    EXPECT_LT(max_att, 2 * kDeg) << c.name;
    EXPECT_NE(faulty.steps.back().health & c.flag, 0u) << c.name;
  }
}

// GNSS with a slowly varying bias (Gauss-Markov, 0.5 m horizontal and 0.7 m vertical stationary
// sigma, 60 s), which the filter does not model (it is told white noise of 0.3 m / 0.5 m): how
// far the estimate follows the bias, how inconsistent it gets, and whether the gate starts
// refusing GNSS. The bound: no seed raises kRejectingGnss, so a flight would not lose its
// position source to the unmodelled bias. Then the same with the filter told the fix's whole
// error, white and bias together (what the flight task does, docs/estimator.md "GNSS bias"):
// less inconsistent, asserted.
TEST(NavEkf, GnssWithUnmodelledGaussMarkovBias) {
  TruthNoise noise;
  noise.gnss_bias_xy = 0.5;
  noise.gnss_bias_z = 0.7;
  double mean_nees[2] = {0, 0};
  for (int inflated = 0; inflated < 2; ++inflated) {
    double sq = 0, nees = 0;
    int n = 0;
    std::uint32_t rejected = 0, received = 0, flagged_seeds = 0;
    for (int s = 0; s < kSeeds; ++s) {
      SimSpec spec;
      spec.seed = 8000 + static_cast<std::uint64_t>(s);
      spec.record_nees = true;
      if (inflated == 1) {
        spec.assumed_gnss_xy = std::hypot(noise.gnss_xy, noise.gnss_bias_xy);
        spec.assumed_gnss_z = std::hypot(noise.gnss_z, noise.gnss_bias_z);
      }
      const SimResult r = simulate(spec, noise);
      ASSERT_FALSE(r.steps.empty());
      bool flagged = false;
      for (const StepRecord& st : r.steps) {
        flagged = flagged || (st.health & kRejectingGnss) != 0;
        if (st.t_s < 10) continue;
        sq += st.pos_err.squaredNorm();
        nees += st.nees;
        ++n;
      }
      flagged_seeds += flagged ? 1u : 0u;
      rejected += r.counters.sensor[0].rejected_gate;
      received += r.counters.sensor[0].received;
    }
    std::printf("[ measured ] GNSS with an unmodelled Gauss-Markov bias (0.5 m xy, 0.7 m z, 60 s), %d seeds, 10-60 s, "
                "filter told %s: position RMS %.3f m, mean NEES %.1f (16 if consistent); GNSS gated %u of %u; seeds with "
                "kRejectingGnss %u\n", kSeeds, inflated ? "white + bias (0.583 m, 0.860 m)" : "the white noise (0.3 m, 0.5 m)",
                std::sqrt(sq / n), nees / n, rejected, received, flagged_seeds);
    EXPECT_EQ(flagged_seeds, 0u);
    mean_nees[inflated] = nees / n;
  }
  EXPECT_LT(mean_nees[1], 0.6 * mean_nees[0]) << "the inflated sigma covers part of the bias";
}

Ekf converged_filter(std::uint64_t seed) {
  Ekf ekf;
  EkfInit init;
  const Kinematics k0 = kinematics(0);
  init.att = to_quat(k0.att);
  init.vel_mps = to_vec3(k0.vel);
  init.pos_m = to_vec3(k0.pos);
  EkfConfig cfg;
  cfg.horizon_periods = 12;
  EXPECT_TRUE(ekf.init(cfg, init));
  Truth truth(seed, TruthNoise{});
  for (int k = 1; k <= 200; ++k) {
    const ImuIntegrals m = truth.imu((k - 1) * kPeriod_s);
    const auto t_us = static_cast<std::uint64_t>(k) * 10'000u;
    EXPECT_TRUE(ekf.predict(ImuDelta{t_us, kPeriod_s, to_vec3(m.dangle), to_vec3(m.dvel)}));
    const Kinematics kin = kinematics(k * kPeriod_s);
    ekf.fuse_mag(MagSample{t_us, to_vec3(truth.mag(kin))});
  }
  return ekf;
}

// A GNSS sample 50 m off is refused by the gate, counted, and leaves the state as it was;
// rejection_limit such samples in a row raise the rejecting flag.
TEST(NavEkf, GateRejectsOutliersAndCountsThem) {
  Ekf ekf = converged_filter(7);
  const Nominal before = ekf.horizon_state();
  const std::uint64_t h = ekf.horizon_time_us();
  const Kinematics kin = kinematics(static_cast<double>(h) * 1e-6);
  Vec3 far = to_vec3(kin.pos);
  far[0] += 50;
  EXPECT_TRUE(ekf.fuse_gnss(GnssSample{h, far, to_vec3(kin.vel)}));  // admitted, then gated
  EXPECT_EQ(ekf.counters().sensor[0].rejected_gate, 1u);
  EXPECT_EQ(ekf.counters().sensor[0].fused, 0u);
  EXPECT_GT(ekf.counters().sensor[0].last_test_ratio, 1.0);
  EXPECT_EQ(ekf.horizon_state().pos_m, before.pos_m);
  EXPECT_EQ(ekf.horizon_state().att, before.att);
  EXPECT_EQ(ekf.health().flags & kRejectingGnss, 0u);
  Truth truth(8, TruthNoise{});
  for (std::uint32_t i = 1; i < ekf.config().rejection_limit; ++i) {
    const auto t_us = h + 120'000u + i * 10'000u;
    const ImuIntegrals m = truth.imu(static_cast<double>(t_us) * 1e-6 - kPeriod_s);
    ASSERT_TRUE(ekf.predict(ImuDelta{t_us, kPeriod_s, to_vec3(m.dangle), to_vec3(m.dvel)}));
    EXPECT_TRUE(ekf.fuse_gnss(GnssSample{ekf.horizon_time_us(), far, to_vec3(kin.vel)}));
  }
  EXPECT_EQ(ekf.counters().sensor[0].rejected_gate, ekf.config().rejection_limit);
  EXPECT_NE(ekf.health().flags & kRejectingGnss, 0u);
}

// A run of rejections of GNSS ends in a reset to it (EkfConfig::gnss_reset_rejections, EKF2's
// reset after a timeout): a receiver whose fixes jumped by 50 m is refused sample by sample
// (kRejectingGnss raised after rejection_limit), then, at the limit, the position and velocity
// are set to the fix with the fix's variance, counted; the fixes that follow are fused again
// and the flag clears. Without the reset (limit 0) the filter refuses them for good.
TEST(NavEkf, SustainedRejectionEndsInAResetToTheMeasurement) {
  for (const std::uint32_t limit : {25u, 0u}) {
    Ekf ekf;
    {
      EkfInit init;
      const Kinematics k0 = kinematics(0);
      init.att = to_quat(k0.att);
      init.vel_mps = to_vec3(k0.vel);
      init.pos_m = to_vec3(k0.pos);
      EkfConfig cfg;
      cfg.gnss_reset_rejections = limit;
      ASSERT_TRUE(ekf.init(cfg, init));
    }
    Truth truth(11, TruthNoise{});
    std::uint32_t flagged_at = 0, reset_at = 0;
    const Vec3 offset{50, 0, 0};
    for (int k = 1; k <= 1500; ++k) {
      const ImuIntegrals m = truth.imu((k - 1) * kPeriod_s);
      const auto t_us = static_cast<std::uint64_t>(k) * 10'000u;
      ASSERT_TRUE(ekf.predict(ImuDelta{t_us, kPeriod_s, to_vec3(m.dangle), to_vec3(m.dvel)}));
      const Kinematics kin = kinematics(k * kPeriod_s);
      ekf.fuse_mag(MagSample{t_us, to_vec3(truth.mag(kin))});
      if (k % 20 != 0) continue;  // 5 Hz, valid now (the horizon waits for it)
      Vec3 p = to_vec3(kin.pos);
      if (k > 400) p = add(p, offset);  // from 4 s on the fixes are 50 m off
      ASSERT_TRUE(ekf.fuse_gnss(GnssSample{t_us, p, to_vec3(kin.vel)}));
      const SensorCounters& c = ekf.counters().sensor[0];
      if (flagged_at == 0 && (ekf.health().flags & kRejectingGnss) != 0) flagged_at = c.rejected_gate;
      if (reset_at == 0 && c.resets > 0) reset_at = c.rejected_gate;
    }
    const SensorCounters& c = ekf.counters().sensor[0];
    SCOPED_TRACE(limit);
    EXPECT_EQ(flagged_at, ekf.config().rejection_limit);
    if (limit == 0) {
      EXPECT_EQ(c.resets, 0u);
      // Every fix after the jump refused but the last, still waiting for the horizon.
      EXPECT_EQ(c.rejected_gate, (1500u - 400u) / 20u - 1u);
      EXPECT_EQ(c.fused, 400u / 20u);
      EXPECT_NE(ekf.health().flags & kRejectingGnss, 0u);
      continue;
    }
    std::printf("[ measured ] 50 m GNSS jump at 4 s: kRejectingGnss after %u rejections, a reset after %u; "
                "%u of %u fixes fused in all; x error against the shifted fixes at the end %.3f m\n",
                flagged_at, reset_at, c.fused, c.received,
                ekf.state().pos_m[0] - (kinematics(15.0).pos.x() + 50));
    EXPECT_EQ(c.resets, 1u);
    EXPECT_EQ(reset_at, limit);
    EXPECT_EQ(c.rejected_gate, limit) << "after the reset every fix passes the gate";
    EXPECT_EQ(ekf.health().flags & kRejectingGnss, 0u);
    EXPECT_LT(std::fabs(ekf.state().pos_m[0] - (kinematics(15.0).pos.x() + 50)), 1.0) << "on the new fixes";
  }
}

// A lost RawIMU period (Ekf::hold_imu): the interval is predicted with the last one received,
// counted, with the extra process noise of a held interval, and the filter stays healthy up to
// max_held_imu_periods in a row; one more raises kImuLost, which the next real interval clears.
TEST(NavEkf, LostImuIntervalsAreHeldThenFlagged) {
  Ekf ekf;
  {
    EkfInit init;
    const Kinematics k0 = kinematics(0);
    init.att = to_quat(k0.att);
    init.vel_mps = to_vec3(k0.vel);
    init.pos_m = to_vec3(k0.pos);
    ASSERT_TRUE(ekf.init(EkfConfig{}, init));
  }
  EXPECT_FALSE(ekf.hold_imu(10'000u)) << "nothing to hold before the first interval";
  Truth truth(12, TruthNoise{});
  const std::uint32_t limit = ekf.config().max_held_imu_periods;
  double worst_held_err = 0, worst_real_err = 0;
  for (int k = 1; k <= 3000; ++k) {
    const ImuIntegrals m = truth.imu((k - 1) * kPeriod_s);
    const auto t_us = static_cast<std::uint64_t>(k) * 10'000u;
    // Lost: every 7th period from 5 s on, 5 in a row at 20 s, limit + 1 in a row from 25 s.
    const bool lost = (k > 500 && k % 7 == 0) || (k > 2000 && k <= 2005) ||
                      (k > 2500 && k <= 2500 + static_cast<int>(limit) + 1);
    if (lost) {
      ASSERT_TRUE(ekf.hold_imu(t_us));
    } else {
      ASSERT_TRUE(ekf.predict(ImuDelta{t_us, kPeriod_s, to_vec3(m.dangle), to_vec3(m.dvel)}));
    }
    const Kinematics kin = kinematics(k * kPeriod_s);
    ekf.fuse_mag(MagSample{t_us, to_vec3(truth.mag(kin))});
    if (k % 20 == 0) ekf.fuse_gnss(GnssSample{t_us, to_vec3(truth.gnss_pos(kin)), to_vec3(truth.gnss_vel(kin))});
    EXPECT_EQ(ekf.state().time_us, t_us);
    const double err = (kin.pos - to_eigen(ekf.state().pos_m)).norm();
    if (k > 500 && k <= 2400) (lost ? worst_held_err : worst_real_err) = std::fmax(lost ? worst_held_err : worst_real_err, err);
    const bool flagged = (ekf.health().flags & kImuLost) != 0;
    const int run_end = 2500 + static_cast<int>(limit);
    if (k == run_end) {
      EXPECT_FALSE(flagged) << "limit held intervals are fine";
    } else if (k == run_end + 1) {
      EXPECT_TRUE(flagged) << "one more is an IMU loss";
    } else if (k == run_end + 2) {
      EXPECT_FALSE(flagged) << "a real interval clears it";
    } else if (k < 2500) {
      EXPECT_FALSE(flagged) << k;
    }
  }
  std::printf("[ measured ] held IMU intervals: %u (longest run %u); output position error 5-24 s at most "
              "%.3f m on held ticks, %.3f m on the others\n",
              ekf.counters().held_imu, ekf.counters().longest_hold, worst_held_err, worst_real_err);
  EXPECT_EQ(ekf.counters().longest_hold, limit + 1);
  EXPECT_GT(ekf.counters().held_imu, 300u);
  EXPECT_LT(worst_held_err, 1.0);
  EXPECT_EQ(ekf.counters().sensor[0].rejected_gate, 0u);
}

// Bad input is refused with nothing changed: a non-finite or non-advancing IMU delta, a
// measurement from the future, one already behind the horizon, a non-finite one, a bad config.
TEST(NavEkf, RefusesBadInputAndChangesNothing) {
  Ekf ekf = converged_filter(9);
  const Nominal before = ekf.horizon_state();
  const NavState out_before = ekf.state();
  const std::uint64_t now = out_before.time_us;
  ImuDelta nan_imu{now + 10'000u, kPeriod_s, {std::nan(""), 0, 0}, {0, 0, 9.81 * kPeriod_s}};
  EXPECT_FALSE(ekf.predict(nan_imu));
  EXPECT_FALSE(ekf.predict(ImuDelta{now, kPeriod_s, {}, {0, 0, 9.81 * kPeriod_s}}));  // time not advancing
  EXPECT_FALSE(ekf.predict(ImuDelta{now + 10'000u, 0.0, {}, {}}));                   // dt = 0
  EXPECT_EQ(ekf.counters().bad_imu, 3u);
  EXPECT_FALSE(ekf.fuse_gnss(GnssSample{now + 100'000u, {}, {}}));                    // future
  EXPECT_FALSE(ekf.fuse_gnss(GnssSample{ekf.horizon_time_us() - 50'000u, {}, {}}));  // behind the horizon
  EXPECT_FALSE(ekf.fuse_baro(BaroSample{now, std::nan("")}));
  EXPECT_FALSE(ekf.fuse_mag(MagSample{now, {0, 0, 0}}));
  EXPECT_FALSE(ekf.fuse_mocap(MocapSample{now, {}, {0, 0, 0, 0}}));
  EXPECT_EQ(ekf.counters().sensor[0].rejected_input, 1u);
  EXPECT_EQ(ekf.counters().sensor[0].rejected_late, 1u);
  EXPECT_EQ(ekf.counters().sensor[2].rejected_input, 1u);
  EXPECT_EQ(ekf.counters().sensor[3].rejected_input, 1u);
  EXPECT_EQ(ekf.counters().sensor[1].rejected_input, 1u);
  EXPECT_EQ(ekf.horizon_state().pos_m, before.pos_m);
  EXPECT_EQ(ekf.horizon_state().att, before.att);
  EXPECT_EQ(ekf.state().pos_m, out_before.pos_m);
  EXPECT_EQ(ekf.health().flags & kNumerical, 0u);

  Ekf fresh;
  EkfConfig bad;
  bad.horizon_periods = kMaxHorizonPeriods + 1;
  EXPECT_FALSE(fresh.init(bad, EkfInit{}));
  bad = EkfConfig{};
  bad.gnss_pos_xy_m = 0;
  EXPECT_FALSE(fresh.init(bad, EkfInit{}));
  EXPECT_NE(fresh.health().flags & kNotInitialised, 0u);
  EXPECT_FALSE(fresh.predict(ImuDelta{10'000u, kPeriod_s, {}, {}}));
}

// Health: not initialised before init; not aligned with a 30 deg attitude sigma; a position
// timeout when nothing gives position; covariance bounded (the clamp) during a long coast.
TEST(NavEkf, HealthFlagsFollowTheFilter) {
  Ekf ekf;
  EXPECT_EQ(ekf.health().flags, static_cast<std::uint32_t>(kNotInitialised));
  EkfInit init;
  init.att_sigma_rad = 30 * kDeg;
  ASSERT_TRUE(ekf.init(EkfConfig{}, init));
  EXPECT_NE(ekf.health().flags & kNotAligned, 0u);
  EXPECT_EQ(ekf.health().flags & kPositionTimeout, 0u);
  for (int k = 1; k <= 300; ++k)  // 3 s at rest, no measurement
    ASSERT_TRUE(ekf.predict(ImuDelta{static_cast<std::uint64_t>(k) * 10'000u, kPeriod_s, {}, {0, 0, 9.81 * kPeriod_s}}));
  EXPECT_NE(ekf.health().flags & kPositionTimeout, 0u);
  EXPECT_FALSE(ekf.health().healthy());
  // Coasting for 10 min: variances clamped at max_variance (counted), never beyond.
  for (int k = 301; k <= 60'300; ++k)
    ASSERT_TRUE(ekf.predict(ImuDelta{static_cast<std::uint64_t>(k) * 10'000u, kPeriod_s, {}, {0, 0, 9.81 * kPeriod_s}}));
  for (const Real v : ekf.covariance_diag()) EXPECT_LE(v, ekf.config().max_variance);
  EXPECT_GT(ekf.counters().variance_clamps, 0u);
  EXPECT_NE(ekf.health().flags & kCovarianceBlowup, 0u);
  EXPECT_EQ(ekf.health().flags & kNumerical, 0u);
}

}  // namespace
}  // namespace windhover::nav::test
