// Fault specifications for seeded fault injection on the CAN link (docs/faults.md):
//   drop:P            each frame lost with probability P
//   burst             every frame lost
//   delay:MS          every frame delivered MS milliseconds late
//   duplicate:P       each frame delivered twice with probability P
//   reorder:P         each frame held back behind the next one with probability P
//   bitflip:P         one random data bit of each frame flipped with probability P
//   freeze            sensor values stop changing while the counters advance
//   esc-link          rotor commands not delivered
//   sensor-bias:SIGNAL:VALUE  VALUE (in the signal's unit) added to one sensor signal
//                     (pos_x ... rate_r as in docs/can-protocol.md; x, y, z mean pos_x, pos_y, pos_z)
// and the faults of the plant's sensor models (sitl/sensors/, the mocap and gnss profiles),
// injected in the sensors' output, not on the link (sitl/sensors/sensor_faults.hpp):
//   gnss-outage       the receiver sends no fix (no Fix2)
//   imu-bias-jump:AXIS:VALUE  a step of VALUE in one IMU bias, body frame: gx gy gz [rad/s]
//                     (gyroscope), ax ay az [m/s^2] (accelerometer)
//   gyro-stuck:AXIS   one gyroscope axis (x y z, body) holds its last value
//   baro-step:METRES  the barometric altitude steps by METRES (its pressure with it)
//   mag-interference:GAUSS  a field of GAUSS added to the magnetometer along its body X axis
// each optionally limited to a window @START-END in seconds of flight time (START <= t < END),
// e.g. drop:0.1@0-15, burst@5-5.2, freeze@6-15.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sitl/sensors/sensor_params.hpp"

namespace windhover::sitl {

enum class FaultKind : std::uint8_t {
  kDrop,
  kBurst,
  kDelay,
  kDuplicate,
  kReorder,
  kBitflip,
  kFreeze,
  kEscLink,
  kSensorBias,
  kGnssOutage,
  kImuBiasJump,
  kGyroStuck,
  kBaroStep,
  kMagInterference,
};

/// Whether a kind acts on the plant's sensor models (sitl/sensors/) rather than on the CAN link.
[[nodiscard]] constexpr bool is_sensor_model_fault(FaultKind k) noexcept {
  return k == FaultKind::kGnssOutage || k == FaultKind::kImuBiasJump || k == FaultKind::kGyroStuck ||
         k == FaultKind::kBaroStep || k == FaultKind::kMagInterference;
}

/// imu-bias-jump's axes: 0..2 the gyroscope's x y z [rad/s], 3..5 the accelerometer's [m/s^2].
inline constexpr std::size_t kImuAxisCount = 6;

struct FaultSpec {
  FaultKind kind = FaultKind::kDrop;
  double probability = 1.0;   ///< drop, duplicate, reorder, bitflip; 1 for the others
  double delay_ms = 0.0;      ///< delay
  std::size_t signal = 0;     ///< sensor-bias: index into the sensor signals (0 pos_x .. 14 rate_r)
  double bias = 0.0;          ///< sensor-bias, imu-bias-jump, baro-step, mag-interference: the
                              ///< value added, in its unit (rad/s, m/s^2, m, gauss)
  std::size_t axis = 0;       ///< imu-bias-jump: 0..5 (gx gy gz ax ay az); gyro-stuck: 0..2 (x y z)
  double start_s = 0.0;
  double end_s = std::numeric_limits<double>::infinity();

  [[nodiscard]] bool active(double t_s) const noexcept { return t_s >= start_s && t_s < end_s; }
};

/// Every kind's syntax, comma-separated ("drop:P, burst, delay:MS, ..."), from the one table
/// the parser uses.
std::string fault_kinds_syntax();

/// Parses one SPEC; on failure returns nullopt and says what is wrong in error.
std::optional<FaultSpec> parse_fault_spec(std::string_view spec, std::string& error);

/// The canonical text of a spec (parse_fault_spec(to_string(s)) gives s back).
std::string to_string(const FaultSpec& spec);

/// Empty when every spec can act on a flight with these sensors, otherwise the one-line reason:
/// a sensor model's fault needs its sensor in the profile (gnss-outage a GNSS receiver, the IMU
/// faults an IMU, ...), and freeze and sensor-bias need the perfect-state snapshot frames, which
/// only the ideal profile sends. At most kMaxSensorFaults sensor model faults per flight.
std::string sensor_fault_refusal(const std::vector<FaultSpec>& specs, const SensorSuiteParams& sensors);
inline constexpr std::size_t kMaxSensorFaults = 8;

/// Name of imu-bias-jump's axis `index` (0..5) or, for gyro-stuck, of a body axis (0..2).
std::string_view imu_axis_name(std::size_t index) noexcept;

/// Name of the sensor signal `index` (0 pos_x .. 14 rate_r), as sensor-bias takes it.
std::string_view sensor_signal_name(std::size_t index) noexcept;
inline constexpr std::size_t kSensorSignalCount = 15;

}  // namespace windhover::sitl
