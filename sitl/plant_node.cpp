#include "sitl/plant_node.hpp"

#include "firmware/can/dronecan.hpp"
#include "firmware/can/sensor_frames.hpp"

namespace windhover::sitl {

void PlantNode::publish() noexcept {
  if (plant_.sensors().active()) {
    sensor_pub_.publish(plant_.sensors().output(), port_);
    ++cnt_.snapshots_sent;
  } else {
    publish_snapshot();
  }
  if (!publish_truth_) return;
  const PlantTruth t = plant_.truth();
  std::array<hal::CanFrame, can::kTruthFrameCount> tf;
  cnt_.clipped_fields += can::encode_truth_frames({t.mass_kg, t.dist_mps2}, truth_counter_, tf);
  truth_counter_.advance();
  for (const hal::CanFrame& f : tf) {
    if (port_.send(f) != hal::SendStatus::kOk) ++cnt_.send_failures;
  }
}

void PlantNode::publish_snapshot() noexcept {
  const can::SensorSample s = sensor_sample(plant_.sense(), plant_.tick());
  std::array<hal::CanFrame, can::kSensorFrameCount> frames;
  cnt_.clipped_fields += can::encode_sensor_frames(s, sensor_counter_, frames);
  sensor_counter_.advance();
  for (const hal::CanFrame& f : frames) {
    if (port_.send(f) != hal::SendStatus::kOk) ++cnt_.send_failures;
  }
  ++cnt_.snapshots_sent;
}

void PlantNode::receive() noexcept {
  hal::ReceivedFrame rf;
  while (port_.receive(rf)) {
    can::dronecan::RawCommand cmd;
    can::dronecan::TransferInfo info;
    const can::dronecan::Status st = can::dronecan::decode_raw_command(rf.frame, cmd, info);
    if (st == can::dronecan::Status::kNotExtended || st == can::dronecan::Status::kWrongType ||
        st == can::dronecan::Status::kServiceFrame) {
      ++cnt_.foreign_frames;  // not a RawCommand (sensor frames, NodeStatus, ...)
      continue;
    }
    if (st != can::dronecan::Status::kOk) {
      ++cnt_.bad_commands;
      continue;
    }
    const auto ahead = static_cast<std::uint8_t>((info.transfer_id - last_tid_) & 31u);
    const bool expired = rf.timestamp_us >= last_tid_us_ + kEscTimeout_us;
    if (have_tid_ && !expired && (ahead == 0 || ahead >= 16)) {
      ++cnt_.stale_commands;
      continue;
    }
    have_tid_ = true;
    last_tid_ = info.transfer_id;
    last_tid_us_ = rf.timestamp_us;
    escs_.command(cmd.cmd, cmd.count, rf.timestamp_us);
    ++cnt_.commands;
  }
}

void PlantNode::advance(std::uint64_t now_us) noexcept {
  plant_.set_rotor_speeds(escs_.output(now_us));
  plant_.step_period();
}

}  // namespace windhover::sitl
