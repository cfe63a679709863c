// The plant as a CAN node: publishes the sensor snapshot (and, in SITL, the disturbance
// truth) of each tick, feeds received RawCommands to the ESCs, and integrates one period.
#pragma once

#include <cstdint>

#include "firmware/can/e2e.hpp"
#include "firmware/can/sensor_frames.hpp"
#include "hal/can_port.hpp"
#include "sitl/esc.hpp"
#include "sitl/plant.hpp"
#include "sitl/sensor_node.hpp"

namespace windhover::sitl {

/// The sensor frames' content of reading r at plant tick `tick` (its tick field modulo 2^24).
[[nodiscard]] inline can::SensorSample sensor_sample(const SensorReading& r, std::uint64_t tick) noexcept {
  can::SensorSample s;
  s.pos_m = r.pos_m;
  s.vel_mps = r.vel_mps;
  s.acc_mps2 = r.acc_mps2;
  s.att_rad = r.att_rad;
  s.rate_radps = r.rate_radps;
  s.tick = static_cast<std::uint32_t>(tick % can::kTickModulus);
  return s;
}

struct PlantNodeCounters {
  std::uint64_t snapshots_sent = 0;
  std::uint64_t clipped_fields = 0;     ///< sensor/truth values saturated by the codec
  std::uint64_t commands = 0;           ///< RawCommands accepted
  std::uint64_t bad_commands = 0;       ///< RawCommand frames that failed to decode
  std::uint64_t foreign_frames = 0;     ///< other frames seen (e.g. NodeStatus)
  /// RawCommands dropped because their transfer ID was not newer than the last applied one
  /// (a duplicate, or an older command overtaken by a newer one).
  std::uint64_t stale_commands = 0;
  std::uint64_t send_failures = 0;
};

class PlantNode {
 public:
  PlantNode(Plant& plant, hal::CanPort& port, bool publish_truth) noexcept
      : plant_(plant), port_(port), escs_(plant.config().airframe.esc), publish_truth_(publish_truth),
        sensor_pub_(bus_config(plant)) {}

  /// Sends the sensor frames (0x100..0x107) of the current tick, or, when the plant has sensor
  /// models (a profile other than ideal), their fresh samples as DroneCAN messages and mocap
  /// frames (sensor_node.hpp); then the truth frames.
  void publish() noexcept;
  /// Drains the port; RawCommands go to the ESCs, stamped with their receive time. A command
  /// whose transfer ID is not ahead of the last applied one (modulo 32, by less than half the
  /// range) is a duplicate or overtaken and is dropped, unless the last one is older than the
  /// ESC timeout (the sender may have restarted its transfer IDs).
  void receive() noexcept;
  /// Applies the ESC outputs at now_us and integrates one control period.
  void advance(std::uint64_t now_us) noexcept;

  [[nodiscard]] const PlantNodeCounters& counters() const noexcept { return cnt_; }
  [[nodiscard]] const EscBank& escs() const noexcept { return escs_; }
  [[nodiscard]] const SensorNodeCounters& sensor_counters() const noexcept { return sensor_pub_.counters(); }

 private:
  void publish_snapshot() noexcept;
  Plant& plant_;
  hal::CanPort& port_;
  EscBank escs_;
  bool publish_truth_;
  static SensorBusConfig bus_config(const Plant& p) noexcept {
    SensorBusConfig c;
    c.period_s = p.config().period_s;
    return c;
  }
  SensorPublisher sensor_pub_;
  can::AliveCounter sensor_counter_{};
  can::AliveCounter truth_counter_{};
  bool have_tid_ = false;
  std::uint8_t last_tid_ = 0;
  std::uint64_t last_tid_us_ = 0;
  PlantNodeCounters cnt_{};
};

}  // namespace windhover::sitl
