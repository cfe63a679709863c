// The parameters of the plant's sensor models (sitl/sensors/) and the registry of sensor
// profiles a scenario selects: `ideal` (the perfect state the firmware reads today), `mocap`
// (IMU + motion capture, the lab) and `gnss` (IMU + GNSS + barometer + magnetometer, outdoors).
// Header-only, so a program that only names a scenario (windhover-fc) does not link the plant.
//
// Every default and its source: docs/model.md, "Sensors". Units are in the names; densities are
// per square-root hertz (white noise of density N sampled every dt has sigma N / sqrt(dt)).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace windhover::sitl {

enum class SensorProfile : std::uint8_t { kIdeal, kMocap, kGnss };

struct SensorProfileName {
  SensorProfile profile;
  std::string_view name;
  std::string_view summary;
};

inline constexpr std::array<SensorProfileName, 3> kSensorProfiles{{
    {SensorProfile::kIdeal, "ideal", "the perfect state every period, as the paper's simulations"},
    {SensorProfile::kMocap, "mocap", "IMU and 100 Hz motion capture"},
    {SensorProfile::kGnss, "gnss", "IMU, 5 Hz GNSS, barometer and magnetometer"},
}};

constexpr std::string_view name(SensorProfile p) noexcept {
  for (const SensorProfileName& e : kSensorProfiles) {
    if (e.profile == p) return e.name;
  }
  return "unknown";
}
constexpr std::optional<SensorProfile> sensor_profile_from_name(std::string_view n) noexcept {
  for (const SensorProfileName& e : kSensorProfiles) {
    if (e.name == n) return e.profile;
  }
  return std::nullopt;
}

inline constexpr double kDegToRad = 0.017453292519943295;

/// Gyroscope and accelerometer, sampled at the plant's integration rate (1 kHz) and delivered
/// once per control period as delta-angle / delta-velocity (DroneCAN RawIMU's integrals).
/// Defaults: the Analog Devices ADIS16448 set of PX4's Gazebo IMU plugin.
struct ImuParams {
  bool enabled = false;
  double gyro_noise_density_radps_rthz = 3.39198e-4;   ///< white rate noise
  double gyro_random_walk_radps2_rthz = 3.8765e-5;     ///< bias random walk [rad/s /sqrt(s)]
  double gyro_turn_on_bias_radps = 0.5 * kDegToRad;    ///< sigma of the bias drawn at power-on
  double accel_noise_density_mps2_rthz = 4.0e-3;       ///< white specific-force noise
  double accel_random_walk_mps3_rthz = 6.0e-3;         ///< bias random walk [m/s^2 /sqrt(s)]
  double accel_turn_on_bias_mps2 = 0.196;              ///< sigma of the bias drawn at power-on
  std::array<double, 3> gyro_scale_error{};   ///< measured = (1 + e) * true, per body axis
  std::array<double, 3> accel_scale_error{};
  double latency_s = 0.0;  ///< delivery delay of the deltas, whole control periods
};

/// Satellite navigation: position and velocity in the world frame, white noise plus a first-order
/// Gauss-Markov position bias, a fixed latency and outage windows. Rate, latency and correlation
/// time: PX4's Gazebo GPS plugin (5 Hz, 120 ms, 60 s).
struct GnssParams {
  static constexpr std::size_t kMaxOutages = 4;
  bool enabled = false;
  double rate_hz = 5.0;
  double latency_s = 0.12;
  double pos_noise_h_m = 0.3;       ///< white, per sample, X and Y
  double pos_noise_v_m = 0.5;       ///< white, per sample, Z
  double vel_noise_h_mps = 0.1;
  double vel_noise_v_mps = 0.15;
  double pos_bias_h_m = 0.5;        ///< stationary sigma of the Gauss-Markov bias, X and Y
  double pos_bias_v_m = 0.8;
  double bias_correlation_s = 60.0;  ///< tau of the Gauss-Markov bias
  std::uint8_t outage_count = 0;     ///< windows [start, end) in flight seconds without a fix
  std::array<std::array<double, 2>, kMaxOutages> outages{};
};

/// Motion capture (a lab's camera system): position and attitude.
struct MocapParams {
  bool enabled = false;
  double rate_hz = 100.0;
  double latency_s = 0.01;
  double pos_noise_m = 1.0e-3;     ///< white, per sample and axis
  double att_noise_rad = 1.0e-3;   ///< white rotation, per sample and body axis
};

/// Barometric altitude: white noise and a Gauss-Markov drift; reported as static pressure too.
struct BaroParams {
  bool enabled = false;
  double rate_hz = 50.0;
  double latency_s = 0.0;
  double noise_m = 0.1;           ///< white, per sample
  double drift_m = 0.3;           ///< stationary sigma of the Gauss-Markov drift
  double drift_correlation_s = 300.0;
  double ground_pressure_pa = 101325.0;  ///< ISA sea level at Z = 0
  double temperature_k = 288.15;
};

/// Three-axis magnetometer: the body-frame view of a stated earth field, white noise and a
/// constant hard-iron offset. World frame: X east, Y north, Z up.
struct MagParams {
  bool enabled = false;
  double rate_hz = 100.0;
  double latency_s = 0.0;
  double field_gauss = 0.5;           ///< total intensity of the earth field
  double inclination_deg = 60.0;      ///< dip below the horizon
  double declination_deg = 2.0;       ///< magnetic north east of true north (world +Y)
  double noise_density_gauss_rthz = 4.0e-4;  ///< PX4 Gazebo magnetometer: 0.4 mG/sqrt(Hz)
  std::array<double, 3> offset_gauss{};      ///< hard-iron offset in the body frame
};

struct SensorSuiteParams {
  SensorProfile profile = SensorProfile::kIdeal;
  ImuParams imu{};
  GnssParams gnss{};
  MocapParams mocap{};
  BaroParams baro{};
  MagParams mag{};
  std::uint64_t seed = 1;  ///< derived from the scenario's seed by the plant's builder

  [[nodiscard]] constexpr bool any() const noexcept {
    return imu.enabled || gnss.enabled || mocap.enabled || baro.enabled || mag.enabled;
  }
};

/// The sensors of a profile with their default parameters.
constexpr SensorSuiteParams sensor_profile_params(SensorProfile p) noexcept {
  SensorSuiteParams s;
  s.profile = p;
  if (p == SensorProfile::kMocap) {
    s.imu.enabled = true;
    s.mocap.enabled = true;
  } else if (p == SensorProfile::kGnss) {
    s.imu.enabled = true;
    s.gnss.enabled = true;
    s.baro.enabled = true;
    s.mag.enabled = true;
  }
  return s;
}

/// Whether a duration is a whole number (>= 0) of control periods: sensor rates and latencies are
/// on the plant's period grid. Writes the number of periods.
constexpr bool whole_periods(double duration_s, double period_s, std::uint32_t& periods) noexcept {
  if (!(duration_s >= 0.0) || !(period_s > 0.0) || duration_s > 1.0e6 * period_s) return false;
  const double n = duration_s / period_s;
  const auto k = static_cast<std::uint32_t>(n + 0.5);
  const double d = n - static_cast<double>(k);
  if (d > 1e-9 || d < -1e-9) return false;
  periods = k;
  return true;
}

/// The latencies the suite can hold, in control periods (sitl/sensors/sensor_suite.hpp).
inline constexpr std::size_t kSensorHistoryPeriods = 128;  ///< aiding sensors: latency < 128 periods
inline constexpr std::size_t kImuQueuePeriods = 16;        ///< IMU: latency < 16 periods

/// Empty when the parameters are usable with this control period, otherwise what is wrong,
/// naming the parameter as a scenario file does ("gnss.rate_hz: ...").
constexpr std::optional<const char*> check_sensor_params(const SensorSuiteParams& p, double period_s) noexcept {
  std::uint32_t n = 0;
  const auto rate_ok = [&](double hz) { return hz > 0.0 && whole_periods(1.0 / hz, period_s, n) && n >= 1; };
  const auto latency_ok = [&](double s, std::size_t limit) { return whole_periods(s, period_s, n) && n < limit; };
  constexpr std::size_t kH = kSensorHistoryPeriods;
  if (!latency_ok(p.imu.latency_s, kImuQueuePeriods)) return "imu.latency_s: not a whole number of control periods below 16";
  if (!rate_ok(p.gnss.rate_hz)) return "gnss.rate_hz: not a whole number of control periods per sample";
  if (!latency_ok(p.gnss.latency_s, kH)) return "gnss.latency_s: not a whole number of control periods below 128";
  if (!rate_ok(p.mocap.rate_hz)) return "mocap.rate_hz: not a whole number of control periods per sample";
  if (!latency_ok(p.mocap.latency_s, kH)) return "mocap.latency_s: not a whole number of control periods below 128";
  if (!rate_ok(p.baro.rate_hz)) return "baro.rate_hz: not a whole number of control periods per sample";
  if (!latency_ok(p.baro.latency_s, kH)) return "baro.latency_s: not a whole number of control periods below 128";
  if (!rate_ok(p.mag.rate_hz)) return "mag.rate_hz: not a whole number of control periods per sample";
  if (!latency_ok(p.mag.latency_s, kH)) return "mag.latency_s: not a whole number of control periods below 128";
  return std::nullopt;
}

}  // namespace windhover::sitl
