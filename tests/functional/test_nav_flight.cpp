// Flying on real sensors through the onboard EKF (firmware/app/nav_input.*): the frame
// convention between the plant's angles and the EKF's quaternion, and whole flights of the
// paper's payload step with noise-free sensors on the bus, the EKF's estimate checked against
// the plant's truth at every tick.
#include "firmware/app/nav_input.hpp"
#include "firmware/app/flight_task.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "firmware/can/signal_table.hpp"
#include "firmware/control/period.hpp"
#include "hal/bus_observer.hpp"
#include "sitl/fault_spec.hpp"
#include "sitl/sensors/aiding.hpp"
#include "sitl/sensors/rotation.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"
#include "tools/lib/runner/summary.hpp"

#include <nlohmann/json.hpp>

namespace windhover {
namespace {

sitl::Mat3 dcm_of(const nav::Quat& q) {
  const nav::Mat3 r = nav::rotation(q);
  sitl::Mat3 m{};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) m[i][j] = static_cast<double>(r[i][j]);
  return m;
}

/// Angle of the rotation between two DCMs [rad].
double angle_between(const sitl::Mat3& a, const sitl::Mat3& b) {
  const sitl::Vec3 v = sitl::log_so3(sitl::mul(sitl::transpose(a), b));
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

TEST(NavFrames, QuaternionOfThePlantAnglesIsThePlantsBodyRotation) {
  // The plant's R = Rz(pi) Ry(theta) Rx(phi) Rz(psi) (sitl/sensors/rotation.cpp), over a grid of
  // angles up to 60 deg of tilt and any yaw; and back to the same angles.
  int n = 0;
  for (double phi = -1.0; phi <= 1.0; phi += 0.25) {
    for (double theta = -1.0; theta <= 1.0; theta += 0.25) {
      for (double psi = -3.0; psi <= 3.0; psi += 0.5) {
        const std::array<Real, 3> att{Real(phi), Real(theta), Real(psi)};
        const nav::Quat q = app::quat_of_plant_attitude(att);
        EXPECT_LT(angle_between(dcm_of(q), sitl::attitude_dcm({phi, theta, psi})), 1e-12);
        const std::array<Real, 3> back = app::plant_attitude_rad(q);
        EXPECT_NEAR(back[0], phi, 1e-12);
        EXPECT_NEAR(back[1], theta, 1e-12);
        EXPECT_NEAR(back[2], psi, 1e-12);
        ++n;
      }
    }
  }
  EXPECT_EQ(n, 9 * 9 * 13);
}

TEST(NavFrames, BodyRatesBecomeThePlantsEulerRates) {
  // Euler angles moving at given rates; the body rate of R(t) over a short step (the gyro's
  // view) must come back as those rates.
  const double h = 1e-6;
  for (const std::array<double, 6>& c : {std::array<double, 6>{0.3, -0.2, 0.7, 0.5, -0.4, 0.9},
                                         std::array<double, 6>{-0.6, 0.5, -2.0, -1.2, 0.8, -0.3},
                                         std::array<double, 6>{0.0, 0.0, 0.0, 0.1, 0.2, 0.3}}) {
    const sitl::Vec3 a0{c[0], c[1], c[2]}, rates{c[3], c[4], c[5]};
    const sitl::Vec3 am{c[0] + 0.5 * h * c[3], c[1] + 0.5 * h * c[4], c[2] + 0.5 * h * c[5]};
    const sitl::Vec3 a1{c[0] + h * c[3], c[1] + h * c[4], c[2] + h * c[5]};
    const sitl::Vec3 v = sitl::log_so3(sitl::mul(sitl::transpose(sitl::attitude_dcm(a0)), sitl::attitude_dcm(a1)));
    // The body rate at the middle of the step, in the body frame there.
    const sitl::Vec3 w_start{v[0] / h, v[1] / h, v[2] / h};
    const sitl::Mat3 half = sitl::mul(sitl::transpose(sitl::attitude_dcm(am)), sitl::attitude_dcm(a0));
    const sitl::Vec3 w = sitl::mul(half, w_start);
    const std::array<Real, 3> e = app::plant_euler_rates_radps(
        {Real(am[0]), Real(am[1]), Real(am[2])}, {Real(w[0]), Real(w[1]), Real(w[2])});
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(e[i], rates[i], 1e-6) << i;
  }
}

TEST(NavFrames, EulerRatesStayFiniteAtTheRollSingularity) {
  // cos(phi) = 0: thetadot is undefined; the guard gives 0 (and psidot = w_z) instead of inf.
  const Real half_pi = nav::kPi / Real(2);
  const std::array<Real, 3> e = app::plant_euler_rates_radps({half_pi, Real(0.1), Real(0)},
                                                             {Real(0.3), Real(0.2), Real(0.1)});
  for (const Real v : e) EXPECT_TRUE(std::isfinite(v));
  EXPECT_EQ(e[0], Real(0.3));
  // Just off it the formula holds: thetadot = w_y / cos(phi).
  const std::array<Real, 3> near = app::plant_euler_rates_radps({Real(1.5), Real(0), Real(0)},
                                                                {Real(0), Real(0.2), Real(0)});
  EXPECT_NEAR(near[1], 0.2 / std::cos(1.5), 1e-12);
}

TEST(NavFrames, BarometricHeightInvertsThePlantsIsaPressure) {
  for (double h = -200.0; h <= 3000.0; h += 50.0) {
    const double p = sitl::isa_pressure_pa(101325.0, 288.15, h);
    EXPECT_NEAR(app::isa_height_m(Real(p), Real(101325), Real(288.15)), h, 1e-7) << h;
  }
  EXPECT_TRUE(std::isnan(app::isa_height_m(Real(20000), Real(101325), Real(288.15))));
  EXPECT_TRUE(std::isnan(app::isa_height_m(Real(NAN), Real(101325), Real(288.15))));
}

/// Every tick after the start: the EKF's state against the plant's at the same instant.
class NavErrors final : public tools::RunObserver {
 public:
  explicit NavErrors(const app::FlightTask& task, double from_s) : task_(task), from_s_(from_s) {}
  void on_tick(const tools::TickRecord& r) override {
    const bool had_prev = have_prev_;
    const sitl::Vec3 prev = prev_att_;
    have_prev_ = true;
    prev_att_ = r.state.att_rad;
    if (r.fc == nullptr || r.t_s < from_s_ || !task_.nav().initialised()) return;
    const nav::NavState& s = task_.nav().ekf().state();
    ASSERT_EQ(s.time_us, r.tick * control::kTs_us) << "the estimate is of this tick";
    double dp = 0.0, dv = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      dp += std::pow(static_cast<double>(s.pos_m[i]) - r.state.pos_m[i], 2);
      dv += std::pow(static_cast<double>(s.vel_mps[i]) - r.state.vel_mps[i], 2);
    }
    max_pos_m = std::fmax(max_pos_m, std::sqrt(dp));
    max_vel_mps = std::fmax(max_vel_mps, std::sqrt(dv));
    max_att_rad = std::fmax(max_att_rad, angle_between(dcm_of(s.att), sitl::attitude_dcm(r.state.att_rad)));
    // What the controller flies on: the plant's own angles, and Euler rates. The gyro gives
    // the period's mean rate, so the truth to hold them against is the period's mean Euler
    // rate, (angles_k - angles_k-1) / Ts (the attitude loop moves the rates by several rad/s
    // within one period at the start).
    const std::array<Real, 3> att = app::plant_attitude_rad(s.att);
    const std::array<Real, 3> rates = app::plant_euler_rates_radps(att, s.rate_radps);
    for (std::size_t i = 0; i < 3; ++i) {
      max_angle_rad = std::fmax(max_angle_rad, std::fabs(static_cast<double>(att[i]) - r.state.att_rad[i]));
      // The negative control: the EKF's own right-handed Z-Y-X angles are not the plant's.
      max_naive_angle_rad = std::fmax(max_naive_angle_rad,
                                      std::fabs(static_cast<double>(s.roll_rad) - r.state.att_rad[0]) +
                                          std::fabs(static_cast<double>(s.pitch_rad) - r.state.att_rad[1]) +
                                          std::fabs(static_cast<double>(s.yaw_rad) - r.state.att_rad[2]));
      if (had_prev) {
        const double mean_rate = (r.state.att_rad[i] - prev[i]) / static_cast<double>(control::kTs_s);
        max_rate_radps = std::fmax(max_rate_radps, std::fabs(static_cast<double>(rates[i]) - mean_rate));
      }
    }
    ++ticks;
  }
  double max_pos_m = 0.0, max_vel_mps = 0.0, max_att_rad = 0.0, max_angle_rad = 0.0, max_rate_radps = 0.0;
  double max_naive_angle_rad = 0.0;
  int ticks = 0;

 private:
  const app::FlightTask& task_;
  double from_s_;
  bool have_prev_ = false;
  sitl::Vec3 prev_att_{};
};

sitl::SensorSuiteParams noise_free(sitl::SensorProfile p) {
  sitl::SensorSuiteParams s = sitl::sensor_profile_params(p);
  s.imu.gyro_noise_density_radps_rthz = 0.0;
  s.imu.gyro_random_walk_radps2_rthz = 0.0;
  s.imu.gyro_turn_on_bias_radps = 0.0;
  s.imu.accel_noise_density_mps2_rthz = 0.0;
  s.imu.accel_random_walk_mps3_rthz = 0.0;
  s.imu.accel_turn_on_bias_mps2 = 0.0;
  s.mocap.pos_noise_m = 0.0;
  s.mocap.att_noise_rad = 0.0;
  s.gnss.pos_noise_h_m = s.gnss.pos_noise_v_m = 0.0;
  s.gnss.vel_noise_h_mps = s.gnss.vel_noise_v_mps = 0.0;
  s.gnss.pos_bias_h_m = s.gnss.pos_bias_v_m = 0.0;
  s.baro.noise_m = s.baro.drift_m = 0.0;
  s.mag.noise_density_gauss_rthz = 0.0;
  return s;
}

struct Flown {
  tools::RunResult result;
  double max_pos_m, max_vel_mps, max_att_rad, max_angle_rad, max_rate_radps;
  int ticks;
  double max_naive_angle_rad;
};

Flown fly(sitl::SensorProfile profile, estimation::Mode mode) {
  tools::Scenario sc;  // the paper's payload step on the helical lemniscate, 15 s
  sc.estimator = mode;
  sc.sensors = noise_free(profile);
  auto f = std::make_unique<tools::LockstepFlight>(sc);
  NavErrors err(f->task(), 0.5);  // after the initial estimate's first half second
  Flown out{f->run(&err), err.max_pos_m, err.max_vel_mps, err.max_att_rad, err.max_angle_rad,
            err.max_rate_radps, err.ticks, err.max_naive_angle_rad};
  EXPECT_TRUE(f->task().nav().initialised());
  return out;
}

void print(const char* what, const Flown& f) {
  std::printf("%s: max |pos err| %.3g m, |vel err| %.3g m/s, att err %.3g rad, angle err %.3g rad, "
              "Euler-rate err %.3g rad/s over %d ticks; MSE_T %.4f, failsafe transitions %u\n",
              what, f.max_pos_m, f.max_vel_mps, f.max_att_rad, f.max_angle_rad, f.max_rate_radps,
              f.ticks, f.result.metrics.mse_t, static_cast<unsigned>(f.result.failsafe.transitions()));
}

// The bounds. A wrong convention (a roll sign, the missing Rz(pi), Euler rates taken for body
// rates) shows as errors of the size of the motion itself: metres, tenths of a radian, the
// yaw's pi (the negative control below). What is left with noise-free sensors is the filter's
// own lag through the start's transient (its process noise is the real IMU's, so it does not
// follow mocap or GNSS exactly) and the Euler rate against the period's mean: measured
// 0.095 mm / 0.86 mm/s / 0.013 mrad / 4.0 mrad/s on mocap and 0.28 mm / 0.19 mm/s / 0.070 mrad /
// 4.0 mrad/s on gnss (the printed line). Before the delta velocity was integrated in the plant's
// convention (docs/estimator.md, "The wind step under mocap") they were 4.1 mm / 2.9 cm/s /
// 1.2 mrad on mocap: the bounds, a few times the measured values, would catch that again.
void expect_truth(const Flown& f) {
  EXPECT_EQ(f.ticks, 1450);
  EXPECT_EQ(f.result.failsafe.transitions(), 0u);
  EXPECT_EQ(f.result.fc.missed_snapshots, 1u) << "only tick 0, before the first IMU interval";
  EXPECT_LT(f.max_pos_m, 1e-3);
  EXPECT_LT(f.max_vel_mps, 3e-3);
  EXPECT_LT(f.max_att_rad, 3e-4);
  EXPECT_LT(f.max_angle_rad, 3e-4);
  EXPECT_LT(f.max_rate_radps, 1e-2);
  EXPECT_GT(f.max_naive_angle_rad, 3.0) << "the EKF's Z-Y-X angles would have flown the wrong attitude";
}

TEST(NavFlight, NoiseFreeMocapThroughTheEkfMatchesTheTruth) {
  const Flown f = fly(sitl::SensorProfile::kMocap, estimation::Mode::kNominal);
  print("mocap", f);
  expect_truth(f);
}

TEST(NavFlight, NoiseFreeGnssThroughTheEkfMatchesTheTruth) {
  const Flown f = fly(sitl::SensorProfile::kGnss, estimation::Mode::kNominal);
  print("gnss", f);
  expect_truth(f);
}

// The gate of tools/lib/cli/sensor_gate.hpp opens on this: windhover-sim's flight (LockstepFlight,
// the same object) of the paper's payload step on the default noisy sensors of both profiles,
// nominal and neuro, seeds 1-3: no failsafe, the EKF healthy throughout, its errors against the
// truth within stated bounds, and neuro ahead of nominal in every seed. The bounds: mocap,
// whose samples are millimetre-exact, within 1 cm and 0.2 deg RMS (measured 1.8-2.1 mm,
// 0.032-0.041 deg); gnss within 2 m and 3 deg RMS, the GNSS's own unmodelled 0.5 m / 0.8 m
// Gauss-Markov bias and the barometer's drift being what the EKF cannot remove (measured
// 0.90-1.08 m, 0.94-2.75 deg). `windhover-sim --sensors gnss --json` prints the same numbers
// under "nav".
TEST(NavFlight, PayloadStepOnRealSensorsWithoutFailsafe) {
  for (const sitl::SensorProfile profile : {sitl::SensorProfile::kMocap, sitl::SensorProfile::kGnss}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      double mse_t[2] = {0.0, 0.0};
      int k = 0;
      for (const estimation::Mode mode : {estimation::Mode::kNominal, estimation::Mode::kNeuro}) {
        tools::Scenario sc;
        sc.estimator = mode;
        sc.seed = seed;
        sc.sensors = sitl::sensor_profile_params(profile);
        const tools::RunResult r = tools::run_scenario(sc);
        const nlohmann::json j = tools::run_json(sc, r);
        SCOPED_TRACE(std::string(sitl::name(profile)) + " " + std::string(estimation::name(mode)) +
                     " seed " + std::to_string(seed));
        std::printf("%s %s seed %llu: MSE_T %.4f, nav pos_rms %.4f m, att_rms %.3f deg, failsafe %s\n",
                    std::string(sitl::name(profile)).c_str(), std::string(estimation::name(mode)).c_str(),
                    static_cast<unsigned long long>(seed), r.metrics.mse_t, r.nav.pos_rms_m,
                    r.nav.att_rms_deg, j["failsafe"]["level"].get<std::string>().c_str());
        EXPECT_EQ(r.failsafe.transitions(), 0u);
        EXPECT_EQ(j["failsafe"]["engaged"], false);
        ASSERT_TRUE(j.contains("nav"));
        EXPECT_EQ(j["nav"]["healthy"], true);
        EXPECT_EQ(j["nav"]["unhealthy_ticks"], 0);
        EXPECT_EQ(j["nav"]["samples"], 1499);
        EXPECT_EQ(r.fc.missed_snapshots, 1u);
        const double pos_bound = profile == sitl::SensorProfile::kMocap ? 0.01 : 2.0;
        const double att_bound = profile == sitl::SensorProfile::kMocap ? 0.2 : 3.0;
        EXPECT_LT(j["nav"]["pos_rms_m"].get<double>(), pos_bound);
        EXPECT_LT(j["nav"]["att_rms_deg"].get<double>(), att_bound);
        EXPECT_GT(j["nav"]["pos_rms_m"].get<double>(), 0.0) << "noisy sensors leave an error";
        mse_t[k++] = r.metrics.mse_t;
      }
      EXPECT_LT(mse_t[1], mse_t[0]) << "neuro beats nominal on the payload step";
    }
  }
}

// Issue 22: 10 % of frames lost (windhover-sim --sensors mocap --fault drop:0.1) loses about half
// of the 7-frame RawIMU transfers. A lost interval is predicted with the last one received
// (Ekf::hold_imu, counted in held_imu), so it is not a lost tick: no failsafe, the EKF healthy at
// the end, every tick flown on a state, and the flight close to the loss-free one. Seeds 1-3,
// nominal.
TEST(NavFlight, LostRawImuTransfersAreHeldNotFatal) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    tools::Scenario sc;
    sc.seed = seed;
    sc.sensors = sitl::sensor_profile_params(sitl::SensorProfile::kMocap);
    const tools::RunResult clean = tools::run_scenario(sc);
    std::string err;
    const auto f = sitl::parse_fault_spec("drop:0.1", err);
    ASSERT_TRUE(f) << err;
    sc.faults.push_back(*f);
    const tools::RunResult r = tools::run_scenario(sc);
    const nlohmann::json j = tools::run_json(sc, r);
    SCOPED_TRACE(seed);
    std::printf("[ measured ] mocap, drop:0.1, seed %llu: %u of 1499 RawIMU decoded, %u held, %u unhealthy ticks, "
                "MSE_T %.4f (loss-free %.4f), nav pos_rms %.4f m, failsafe %s\n",
                static_cast<unsigned long long>(seed), r.nav.imu_intervals, r.nav.held_imu, r.nav.unhealthy_ticks,
                r.metrics.mse_t, clean.metrics.mse_t, r.nav.pos_rms_m, j["failsafe"]["level"].get<std::string>().c_str());
    EXPECT_EQ(j["failsafe"]["engaged"], false);
    EXPECT_LT(r.nav.imu_intervals, 1000u) << "the fault does lose RawIMU transfers";
    EXPECT_GT(r.nav.held_imu, 400u);
    // Every tick from the first decoded interval on is predicted (the filter starts at it).
    EXPECT_GE(r.nav.imu_intervals + r.nav.held_imu, 1495u);
    EXPECT_EQ(r.nav.unhealthy_ticks, 0u);
    EXPECT_EQ(j["nav"]["healthy"], true);
    EXPECT_LT(r.nav.pos_rms_m, 0.01);
    EXPECT_LT(r.metrics.mse_t, 1.05 * clean.metrics.mse_t);
  }
}

/// Worst-case stuffed length of a classic CAN frame with n data bytes (Davis et al. 2007, as
/// tests/firmware/can/test_bus_load.cpp): 34 (11-bit) or 54 (29-bit) bits of header, 13 of
/// tail and the stuff bits.
unsigned frame_bits(const hal::CanFrame& f) {
  const unsigned g = f.extended ? 54u : 34u;
  const unsigned n = 8u * f.len;
  return g + n + 13u + (g + n - 1u) / 4u;
}

/// Every frame on the in-memory bus, by sender (port 0 the plant, port 1 the flight task) and
/// kind.
class BusLoad final : public hal::BusObserver {
 public:
  void on_frame(const hal::ReceivedFrame& rf, std::size_t sender_port) noexcept override {
    const unsigned bits = frame_bits(rf.frame);
    if (sender_port != 0) {
      fc_bits += bits;
      return;
    }
    const bool truth = !rf.frame.extended && (rf.frame.id == can::kIdSimTruthMass || rf.frame.id == can::kIdSimTruthDist);
    (truth ? truth_bits : sensor_bits) += bits;
    if (!truth) ++sensor_frames;
  }
  std::uint64_t sensor_bits = 0, truth_bits = 0, fc_bits = 0, sensor_frames = 0;
};

// The bus load of each profile, measured on the in-memory bus over the paper's payload step
// (15 s, nominal): the sensor traffic (snapshot, or the sensor messages and mocap frames), the
// SITL truth pair, the flight task's commands and status, at 1 Mbit/s. Printed; the checks are
// what the traffic must be (ideal: 8 snapshot frames a tick; mocap: 7-frame RawIMU and 4 mocap
// frames a tick; gnss: RawIMU, mag every tick, baro every other, Fix2 8 frames at 5 Hz).
TEST(NavFlight, BusLoadPerProfile) {
  double sensor_kbps[3] = {};
  int k = 0;
  for (const sitl::SensorProfile profile :
       {sitl::SensorProfile::kIdeal, sitl::SensorProfile::kMocap, sitl::SensorProfile::kGnss}) {
    tools::Scenario sc;
    sc.sensors = sitl::sensor_profile_params(profile);
    BusLoad load;
    const tools::RunResult r = tools::run_scenario(sc, nullptr, &load);
    const double seconds = static_cast<double>(r.ticks) * static_cast<double>(control::kTs_s);
    const auto kbps = [&](std::uint64_t bits) { return static_cast<double>(bits) / seconds / 1e3; };
    std::printf("bus load %s: sensors %.1f kbit/s (%.2f %% of 1 Mbit/s, %.2f frames/tick), truth %.1f, "
                "flight task %.1f, all %.1f kbit/s (%.2f %%)\n",
                std::string(sitl::name(profile)).c_str(), kbps(load.sensor_bits), kbps(load.sensor_bits) / 10.0,
                static_cast<double>(load.sensor_frames) / static_cast<double>(r.ticks), kbps(load.truth_bits),
                kbps(load.fc_bits), kbps(load.sensor_bits + load.truth_bits + load.fc_bits),
                kbps(load.sensor_bits + load.truth_bits + load.fc_bits) / 10.0);
    sensor_kbps[k++] = kbps(load.sensor_bits);
    const double frames_per_tick = static_cast<double>(load.sensor_frames) / static_cast<double>(r.ticks);
    if (profile == sitl::SensorProfile::kIdeal) {
      EXPECT_DOUBLE_EQ(frames_per_tick, 8.0);
    } else if (profile == sitl::SensorProfile::kMocap) {
      EXPECT_NEAR(frames_per_tick, 11.0, 0.02);
    } else {
      EXPECT_NEAR(frames_per_tick, 7.0 + 1.0 + 0.5 + 8.0 / 20.0, 0.02);
    }
  }
  EXPECT_GT(sensor_kbps[1], sensor_kbps[0]);
  EXPECT_GT(sensor_kbps[2], sensor_kbps[0]);
}

TEST(NavFlight, IdealFlightsHaveNoNavSummary) {
  tools::Scenario sc;
  sc.duration_s = 1.0;
  const tools::RunResult r = tools::run_scenario(sc);
  EXPECT_FALSE(r.nav.enabled);
  EXPECT_FALSE(tools::run_json(sc, r).contains("nav"));
}

}  // namespace
}  // namespace windhover

namespace windhover {
namespace {

// The three classes of the EKF's health flags the flight task acts on (app/nav_input.hpp):
// unfit (no sample), hold (flown, the failsafe holds), reported only.
TEST(NavHealth, FlagClasses) {
  EXPECT_FALSE(app::unfit(0));
  for (const std::uint32_t f : {std::uint32_t{nav::kNotInitialised}, std::uint32_t{nav::kNotAligned},
                                std::uint32_t{nav::kCovarianceBlowup}, std::uint32_t{nav::kNumerical}}) {
    EXPECT_TRUE(app::unfit(f)) << f;
  }
  // One aiding sensor refused: fit; any two: unfit.
  const std::uint32_t rejecting[] = {nav::kRejectingGnss, nav::kRejectingMocap, nav::kRejectingBaro,
                                     nav::kRejectingMag};
  for (const std::uint32_t a : rejecting) {
    EXPECT_FALSE(app::unfit(a | nav::kPositionTimeout)) << a;
    for (const std::uint32_t b : rejecting) {
      if (a != b) {
        EXPECT_TRUE(app::unfit(a | b)) << a << " " << b;
      }
    }
  }
  EXPECT_NE(app::kHoldFlags & nav::kPositionTimeout, 0u);
  EXPECT_NE(app::kHoldFlags & nav::kRejectingGnss, 0u);
  EXPECT_NE(app::kHoldFlags & nav::kRejectingMocap, 0u);
  EXPECT_EQ(app::kHoldFlags & (nav::kRejectingBaro | nav::kRejectingMag), 0u);  // reported only
}

}  // namespace
}  // namespace windhover
