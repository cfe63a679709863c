// The faults of the sensor models (sitl/sensors/sensor_faults.hpp): each kind against the
// fault-free flight of the same seed on the default, noisy gnss profile (with mocap added so
// every sensor runs): the fault changes its own sensor's output by exactly its value, only inside
// its window, and nothing else (no other sensor, no noise sample, not the physics).
#include "sitl/sensors/sensor_faults.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sitl/plant.hpp"
#include "sitl/sensors/sensor_suite.hpp"

namespace windhover::sitl {
namespace {

RotorSpeeds manoeuvre(double t) {
  const double w0 = 215.0;
  return {w0 + 12.0 * std::sin(2.1 * t), w0 + 9.0 * std::cos(3.3 * t), w0 - 10.0 * std::sin(1.7 * t) + 6.0,
          w0 + 8.0 * std::sin(4.1 * t + 0.5)};
}

struct Flight {
  std::vector<State> truth;
  std::vector<SensorOutput> out;
  SensorFaultCounters counters{};
};

Flight fly(const std::vector<std::string>& specs, int ticks = 300, std::uint64_t seed = 3) {
  std::vector<FaultSpec> faults;
  for (const std::string& s : specs) {
    std::string err;
    const auto f = parse_fault_spec(s, err);
    EXPECT_TRUE(f) << err;
    if (f) faults.push_back(*f);
  }
  CalmAir air;
  PlantConfig cfg;
  cfg.sensors = sensor_profile_params(SensorProfile::kGnss);
  cfg.sensors.mocap.enabled = true;
  cfg.sensors.seed = seed;
  cfg.sensor_faults = sensor_faults_of(faults);
  Plant plant(cfg, air);
  Flight r;
  r.truth.push_back(plant.state());
  r.out.push_back(plant.sensors().output());
  for (int k = 0; k < ticks; ++k) {
    plant.set_rotor_speeds(manoeuvre(plant.time_s()));
    plant.step_period();
    r.truth.push_back(plant.state());
    r.out.push_back(plant.sensors().output());
  }
  r.counters = plant.sensors().fault_counters();
  return r;
}

// The suite times a sample by its tick as tick * Ts, the same product as here.
bool in_window(std::size_t tick, double from_s, double to_s) {
  const double t = static_cast<double>(tick) * 0.01;
  return t >= from_s && t < to_s;
}

void expect_same_imu(const ImuSample& a, const ImuSample& b, std::size_t k) {
  EXPECT_EQ(a.delta_angle_rad, b.delta_angle_rad) << k;
  EXPECT_EQ(a.delta_velocity_mps, b.delta_velocity_mps) << k;
}

TEST(SensorFaults, OnlyTheSensorModelKindsAreTaken) {
  std::string err;
  const std::vector<FaultSpec> specs = {*parse_fault_spec("drop:0.1", err), *parse_fault_spec("baro-step:2@1-2", err),
                                        *parse_fault_spec("freeze@1-2", err), *parse_fault_spec("gyro-stuck:y", err)};
  const SensorFaults f = sensor_faults_of(specs);
  ASSERT_EQ(f.count, 2u);
  EXPECT_EQ(f.specs[0].kind, FaultKind::kBaroStep);
  EXPECT_EQ(f.specs[1].kind, FaultKind::kGyroStuck);
}

TEST(SensorFaults, GnssOutageWithholdsEveryFixOfItsWindowAndNothingElse) {
  const Flight clean = fly({});
  const Flight out = fly({"gnss-outage@1-2"});
  int withheld = 0;
  for (std::size_t k = 0; k < clean.out.size(); ++k) {
    const GnssSample& a = clean.out[k].gnss;
    const GnssSample& b = out.out[k].gnss;
    if (in_window(k, 1.0, 2.0)) {
      EXPECT_FALSE(b.fresh) << k;  // no Fix2 is sent in the window
      withheld += a.fresh ? 1 : 0;
    } else {
      EXPECT_EQ(a.fresh, b.fresh) << k;
      if (a.fresh) {
        EXPECT_EQ(a.pos_m, b.pos_m) << k;  // the receiver's errors ran on
      }
    }
    EXPECT_EQ(clean.out[k].baro.altitude_m, out.out[k].baro.altitude_m) << k;
    expect_same_imu(clean.out[k].imu, out.out[k].imu, k);
  }
  EXPECT_EQ(withheld, 5);  // 5 Hz over one second
  EXPECT_EQ(out.counters.fixes_withheld, 5u);
  EXPECT_EQ(clean.truth.back().pos_m, out.truth.back().pos_m);  // not the physics
}

TEST(SensorFaults, BaroStepAddsItsMetresInsideTheWindow) {
  const Flight clean = fly({});
  const Flight step = fly({"baro-step:-3.5@1-2"});
  std::uint64_t stepped = 0;
  for (std::size_t k = 0; k < clean.out.size(); ++k) {
    const BaroSample& a = clean.out[k].baro;
    const BaroSample& b = step.out[k].baro;
    ASSERT_EQ(a.fresh, b.fresh) << k;
    if (!a.fresh) continue;
    if (in_window(k, 1.0, 2.0)) {
      EXPECT_NEAR(b.altitude_m - a.altitude_m, -3.5, 1e-12) << k;
      EXPECT_NEAR(b.pressure_pa, isa_pressure_pa(101325.0, 288.15, b.altitude_m), 1e-9) << k;
      EXPECT_GT(b.pressure_pa, a.pressure_pa) << k;  // lower altitude, higher pressure
      ++stepped;
    } else {
      EXPECT_EQ(a.altitude_m, b.altitude_m) << k;
      EXPECT_EQ(a.pressure_pa, b.pressure_pa) << k;
    }
  }
  EXPECT_EQ(stepped, 50u);  // 50 Hz
  EXPECT_EQ(step.counters.baro_samples, 50u);
}

TEST(SensorFaults, MagInterferenceAddsAlongTheBodyXAxis) {
  const Flight clean = fly({});
  const Flight mag = fly({"mag-interference:0.3@1-2", "mag-interference:0.05@1.5-2"});
  for (std::size_t k = 0; k < clean.out.size(); ++k) {
    const MagSample& a = clean.out[k].mag;
    const MagSample& b = mag.out[k].mag;
    ASSERT_EQ(a.fresh, b.fresh) << k;
    const double expected = in_window(k, 1.5, 2.0) ? 0.35 : in_window(k, 1.0, 2.0) ? 0.3 : 0.0;
    EXPECT_NEAR(b.field_gauss[0] - a.field_gauss[0], expected, 1e-12) << k;
    EXPECT_EQ(a.field_gauss[1], b.field_gauss[1]) << k;
    EXPECT_EQ(a.field_gauss[2], b.field_gauss[2]) << k;
  }
}

TEST(SensorFaults, ImuBiasJumpShiftsTheIntegralsByValueTimesTime) {
  const Flight clean = fly({});
  // Periods end at tick k (t = k Ts) and cover [(k - 1) Ts, k Ts].
  const Flight gyro = fly({"imu-bias-jump:gy:0.05@1-2"});
  const Flight acc = fly({"imu-bias-jump:az:-0.5@1-2"});
  for (std::size_t k = 1; k < clean.out.size(); ++k) {
    const bool faulty = in_window(k - 1, 1.0, 2.0);
    const ImuSample& a = clean.out[k].imu;
    const ImuSample& g = gyro.out[k].imu;
    const ImuSample& f = acc.out[k].imu;
    if (!faulty) {
      expect_same_imu(a, g, k);
      expect_same_imu(a, f, k);
      continue;
    }
    // The delta angle is log of the product of the steps' rotations: the 0.05 rad/s over 10 ms
    // adds 5e-4 rad to its axis, up to the coupling with the period's own rotation (a tenth).
    EXPECT_NEAR(g.delta_angle_rad[1] - a.delta_angle_rad[1], 5e-4, 5e-5) << k;
    EXPECT_NEAR(g.delta_angle_rad[0] - a.delta_angle_rad[0], 0.0, 5e-5) << k;
    // The velocity integral gains -0.5 m/s^2 * 10 ms along body z (rotated within the period).
    EXPECT_NEAR(f.delta_velocity_mps[2] - a.delta_velocity_mps[2], -5e-3, 5e-5) << k;
    EXPECT_EQ(f.delta_angle_rad, a.delta_angle_rad) << k;
  }
  EXPECT_EQ(gyro.counters.imu_steps, 1000u);  // 1 kHz for one second
}

TEST(SensorFaults, StuckGyroAxisHoldsItsLastRate) {
  CalmAir air;
  const auto run = [&](bool stuck) {
    std::vector<FaultSpec> specs;
    std::string err;
    if (stuck) specs.push_back(*parse_fault_spec("gyro-stuck:x@1-2", err));
    PlantConfig cfg;
    cfg.sensors = sensor_profile_params(SensorProfile::kMocap);
    cfg.sensors.seed = 5;
    cfg.sensor_faults = sensor_faults_of(specs);
    Plant plant(cfg, air);
    std::vector<Vec3> rates;  // the last step's measured rate of each period
    for (int k = 0; k < 300; ++k) {
      plant.set_rotor_speeds(manoeuvre(plant.time_s()));
      plant.step_period();
      rates.push_back(plant.sensors().imu().last_rate_radps());
    }
    return rates;
  };
  const std::vector<Vec3> clean = run(false), stuck = run(true);
  // Period k covers [k Ts, (k + 1) Ts]; the window's first step is that of period 100.
  const double held = clean[99][0];
  for (std::size_t k = 0; k < clean.size(); ++k) {
    if (k >= 100 && k < 200) {
      EXPECT_EQ(stuck[k][0], held) << k;  // the value of the step before the window, exactly
      EXPECT_NE(clean[k][0], held) << k;  // which the noisy gyro never repeats
    } else {
      EXPECT_EQ(stuck[k][0], clean[k][0]) << k;
    }
    EXPECT_EQ(stuck[k][1], clean[k][1]) << k;  // the other axes untouched
    EXPECT_EQ(stuck[k][2], clean[k][2]) << k;
  }
}

TEST(SensorFaults, RefusedWithoutTheirSensor) {
  std::string err;
  const auto spec = [&](const char* s) { return std::vector<FaultSpec>{*parse_fault_spec(s, err)}; };
  const SensorSuiteParams ideal = sensor_profile_params(SensorProfile::kIdeal);
  const SensorSuiteParams mocap = sensor_profile_params(SensorProfile::kMocap);
  const SensorSuiteParams gnss = sensor_profile_params(SensorProfile::kGnss);
  for (const char* s : {"gnss-outage@5-10", "imu-bias-jump:gx:0.1", "gyro-stuck:z", "baro-step:5", "mag-interference:0.3"}) {
    const std::string why = sensor_fault_refusal(spec(s), ideal);
    EXPECT_NE(why.find("sensor profile \"ideal\" does not have"), std::string::npos) << s << ": " << why;
    EXPECT_EQ(sensor_fault_refusal(spec(s), gnss), "") << s;
  }
  EXPECT_EQ(sensor_fault_refusal(spec("gyro-stuck:z"), mocap), "");
  EXPECT_NE(sensor_fault_refusal(spec("gnss-outage"), mocap).find("a GNSS receiver"), std::string::npos);
  EXPECT_NE(sensor_fault_refusal(spec("baro-step:1"), mocap).find("a barometer"), std::string::npos);
  EXPECT_NE(sensor_fault_refusal(spec("mag-interference:0.1"), mocap).find("a magnetometer"), std::string::npos);
  // The snapshot's faults need the snapshot.
  for (const char* s : {"freeze@6-15", "sensor-bias:z:0.5"}) {
    EXPECT_EQ(sensor_fault_refusal(spec(s), ideal), "") << s;
    EXPECT_NE(sensor_fault_refusal(spec(s), gnss).find("snapshot frames"), std::string::npos) << s;
  }
  // Link faults fly everywhere.
  EXPECT_EQ(sensor_fault_refusal(spec("drop:0.1"), gnss), "");
  std::vector<FaultSpec> many(kMaxSensorFaults + 1, *parse_fault_spec("baro-step:1", err));
  EXPECT_NE(sensor_fault_refusal(many, gnss).find("at most"), std::string::npos);
}

}  // namespace
}  // namespace windhover::sitl
