// The simulated vehicle: rigid body + payload + wind, fixed-step RK4 inside each control
// period, and the noise-free sensor model the controller reads.
#pragma once

#include <array>
#include <cstdint>

#include "sitl/airframe.hpp"
#include "sitl/ground.hpp"
#include "sitl/payload.hpp"
#include "sitl/rigid_body.hpp"
#include "sitl/rotor_map.hpp"
#include "sitl/sensors/sensor_suite.hpp"
#include "sitl/wind.hpp"
#include "sitl/wind_profile.hpp"

namespace windhover::sitl {

/// White Gaussian noise on what the sensors report, one draw per quantity and axis per control
/// period (standard deviations; 0 = noise-free, the paper's sensors).
struct SensorNoise {
  double pos_m = 0.0;
  double vel_mps = 0.0;
  double acc_mps2 = 0.0;
  double att_rad = 0.0;
  double rate_radps = 0.0;
  std::uint64_t seed = 1;
  [[nodiscard]] bool any() const noexcept {
    return pos_m > 0.0 || vel_mps > 0.0 || acc_mps2 > 0.0 || att_rad > 0.0 || rate_radps > 0.0;
  }
};

struct PlantConfig {
  Airframe airframe{};
  PayloadParams payload{};
  double period_s = 0.01;  ///< one control period of the flight controller (the paper's Ts)
  unsigned substeps = 10;  ///< RK4 steps per period: 10 -> 1 kHz
  State initial{{0.0, 0.0, 20.0}, {}, {}, {}};
  SensorNoise sensor_noise{};
  SensorSuiteParams sensors{};  ///< the sensor models (sitl/sensors/); ideal: none
  SensorFaults sensor_faults{};  ///< faults injected in their output (sitl/sensors/sensor_faults.hpp)
  GroundParams ground{};  ///< the ground at z = 0 (its rim radius is the airframe's arm)
};

/// What the flight controller's sensors report (noise-free): the state and the inertial
/// acceleration, the latter as the mean over the last period (Delta v / Ts), i.e. an
/// accelerometer sampled through a boxcar filter of one period.
struct SensorReading {
  std::array<double, 3> pos_m{};
  std::array<double, 3> vel_mps{};
  std::array<double, 3> acc_mps2{};
  std::array<double, 3> att_rad{};
  std::array<double, 3> rate_radps{};
};

struct PlantTruth {
  double mass_kg = 0.0;
  std::array<double, 3> dist_mps2{};
};

class Plant {
 public:
  Plant(const PlantConfig& config, WindModel& wind) noexcept;

  /// Rotor speeds the ESCs hold over the next period [rad/s].
  void set_rotor_speeds(const RotorSpeeds& omega_radps) noexcept {
    omega_ = omega_radps;
    u_ = rotor_inputs(omega_radps);
  }
  /// Integrates [t, t + Ts] and advances the tick.
  void step_period() noexcept;

  [[nodiscard]] std::uint64_t tick() const noexcept { return tick_; }
  [[nodiscard]] double time_s() const noexcept { return static_cast<double>(tick_) * cfg_.period_s; }
  [[nodiscard]] const State& state() const noexcept { return x_; }
  [[nodiscard]] const RotorSpeeds& rotor_speeds() const noexcept { return omega_; }
  [[nodiscard]] SensorReading sense() const noexcept;
  [[nodiscard]] PlantTruth truth() const noexcept;
  [[nodiscard]] const PlantConfig& config() const noexcept { return cfg_; }
  /// What the sensor models produced in the period that ended last (sitl/sensors/).
  [[nodiscard]] const SensorSuite& sensors() const noexcept { return sensors_; }
  /// Contact with the ground so far (sitl/ground.hpp).
  [[nodiscard]] const GroundContact& ground() const noexcept { return ground_.contact(); }

 private:
  Forces forces_at(double t_s, const State& x) const noexcept;

  PlantConfig cfg_;
  WindModel& wind_;
  State x_;
  RotorSpeeds omega_{};
  RotorInputs u_{};  ///< (9) of omega_, held over the period
  std::array<double, 3> mean_acc_mps2_{};
  bool have_mean_acc_ = false;
  std::uint64_t tick_ = 0;
  Ground ground_;
  GaussianNoise sensor_rng_;
  std::array<double, 15> sensor_error_{};  ///< this period's draw: pos, vel, acc, att, rate
  void draw_sensor_error() noexcept;
  SensorSuite sensors_;
};

}  // namespace windhover::sitl
