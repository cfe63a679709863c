// The plant's sensor models on the bus (issue 22): for a profile with sensors (mocap, gnss) the
// plant publishes each fresh sample of SensorSuite::output() as the message a real node would
// send, instead of the perfect-state snapshot:
//   IMU            uavcan.equipment.ahrs.RawIMU (1003), every period, its integrals
//   GNSS           uavcan.equipment.gnss.Fix2 (1063), at the receiver's rate, stamped with the
//                  fix's time of validity; position through firmware/can/geodetic.hpp
//   barometer      uavcan.equipment.air_data.StaticPressure (1028)
//   magnetometer   uavcan.equipment.ahrs.MagneticFieldStrength2 (1002)
//   motion capture the project's frames 0x110..0x113 (firmware/can/mocap_frames.hpp)
// docs/can-protocol.md, "The sensor profiles on the bus", gives priorities and node ID.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/can/dronecan.hpp"
#include "firmware/can/e2e.hpp"
#include "firmware/can/geodetic.hpp"
#include "hal/can_port.hpp"
#include "sitl/sensors/sensor_output.hpp"

namespace windhover::sitl {

/// The DroneCAN node ID and priorities of the plant's sensor messages.
struct SensorBusConfig {
  std::uint8_t node_id = 20;
  std::uint8_t imu_priority = 4;
  std::uint8_t gnss_priority = 16;
  std::uint8_t baro_priority = 20;
  std::uint8_t mag_priority = 20;
  can::GeodeticOrigin origin{};
  double period_s = 0.01;  ///< the plant's control period: mocap's time of validity in ticks
};

struct SensorNodeCounters {
  std::uint64_t imu = 0, gnss = 0, mocap = 0, baro = 0, mag = 0;  ///< messages sent
  std::uint64_t frames = 0;           ///< CAN frames of them
  std::uint64_t encode_failures = 0;  ///< a message its encoder refused (not sent)
  std::uint64_t clipped_fields = 0;   ///< mocap fields saturated by the codec
  std::uint64_t send_failures = 0;
};

/// Geodetic coordinates of a world position (geodetic.hpp's tangent plane).
struct Geodetic {
  double latitude_deg = 0.0, longitude_deg = 0.0, height_m = 0.0;
};
Geodetic to_geodetic(const std::array<double, 3>& pos_m, const can::GeodeticOrigin& o) noexcept;

class SensorPublisher {
 public:
  explicit SensorPublisher(const SensorBusConfig& config = {}) noexcept : cfg_(config) {}
  /// Sends every fresh sample of out (one control period's) on port.
  void publish(const SensorOutput& out, hal::CanPort& port) noexcept;
  [[nodiscard]] const SensorNodeCounters& counters() const noexcept { return cnt_; }

 private:
  template <class Msg>
  void send_message(const Msg& m, std::uint8_t priority, can::dronecan::TransferId& tid,
                    hal::CanPort& port, std::uint64_t& sent) noexcept;

  SensorBusConfig cfg_;
  can::dronecan::TransferId imu_tid_{}, gnss_tid_{}, baro_tid_{}, mag_tid_{};
  can::AliveCounter mocap_counter_{};
  SensorNodeCounters cnt_{};
};

}  // namespace windhover::sitl
