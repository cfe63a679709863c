// What the plant's sensors produced in one control period (sitl/sensors/sensor_suite.hpp): the
// IMU's integrals over the period and the aiding sensors' samples, each with its time of
// validity (the instant of the vehicle it describes: sample time minus latency) and a flag that
// says whether a new sample arrived in this period. A sensor that is off, not due, in an outage
// or still inside its latency after power-on is not fresh; its last fields are kept.
#pragma once

#include <array>
#include <cstdint>

namespace windhover::sitl {

/// DroneCAN RawIMU's integrals: body frame, expressed in the body frame at the start of the
/// interval (docs/model.md, "Sensors": how the firmware integrates them).
struct ImuSample {
  bool fresh = false;
  double t_valid_s = 0.0;   ///< end of the integration interval
  double interval_s = 0.0;  ///< integration interval
  std::array<double, 3> delta_angle_rad{};
  std::array<double, 3> delta_velocity_mps{};  ///< integral of the specific force (gravity excluded)
};

struct GnssSample {
  bool fresh = false;
  double t_valid_s = 0.0;
  std::array<double, 3> pos_m{};    ///< world frame (X east, Y north, Z up)
  std::array<double, 3> vel_mps{};
};

struct MocapSample {
  bool fresh = false;
  double t_valid_s = 0.0;
  std::array<double, 3> pos_m{};
  std::array<double, 4> quat_wxyz{1.0, 0.0, 0.0, 0.0};  ///< body -> world (sitl/sensors/rotation.hpp)
};

struct BaroSample {
  bool fresh = false;
  double t_valid_s = 0.0;
  double altitude_m = 0.0;      ///< above Z = 0
  double pressure_pa = 0.0;     ///< the same altitude through the ISA troposphere
  double temperature_k = 0.0;
};

struct MagSample {
  bool fresh = false;
  double t_valid_s = 0.0;
  std::array<double, 3> field_gauss{};  ///< body frame
};

struct SensorOutput {
  std::uint64_t tick = 0;  ///< the period that ended: t = tick * Ts
  double t_s = 0.0;
  ImuSample imu{};
  GnssSample gnss{};
  MocapSample mocap{};
  BaroSample baro{};
  MagSample mag{};
};

}  // namespace windhover::sitl
