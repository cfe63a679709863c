#include "tools/lib/canproc/bus_setup.hpp"

#include "tools/lib/canproc/tick_done.hpp"

#include <cstdio>

#include "firmware/can/dronecan.hpp"
#include "firmware/can/sensor_messages.hpp"
#include "firmware/can/signal_table.hpp"

namespace windhover::tools {
namespace {

namespace dc = can::dronecan;
using hal::socketcan::Filter;

// Type ID and service bit of a DroneCAN message ID: any priority, any source node.
constexpr std::uint32_t kAnySourceMask = 0x00FFFF80u;
// Type ID, service bit and source node: any priority.
constexpr std::uint32_t kOneSourceMask = 0x00FFFFFFu;

static_assert(can::kIdSensPosXy == 0x100 && can::kSensorFrameCount == 8,
              "the sensor filter assumes the snapshot is 0x100..0x107");
static_assert(can::kIdMocapPosXy == 0x110 && can::kIdMocapQzTick == 0x113,
              "the mocap filter assumes 0x110..0x113");
static_assert(can::kIdSimTruthMass == 0x1F0 && can::kTruthFrameCount == 2,
              "the truth filter assumes 0x1F0..0x1F1");

void add_sensor_and_truth(std::vector<Filter>& f) {
  f.push_back({can::kIdSensPosXy, 0x7F8u, false});     // 0x100..0x107
  f.push_back({can::kIdSimTruthMass, 0x7FEu, false});  // 0x1F0..0x1F1
}

}  // namespace

std::vector<Filter> flight_controller_filters(std::uint8_t node_id, bool own_frames, bool real_sensors) {
  std::vector<Filter> f;
  add_sensor_and_truth(f);
  if (real_sensors) {
    for (const std::uint16_t type : {dc::kRawImuType.id, dc::kFix2Type.id, dc::kStaticPressureType.id,
                                     dc::kMagneticFieldStrength2Type.id}) {
      f.push_back({dc::message_id(0, type, 0), kAnySourceMask, true});
    }
    f.push_back({can::kIdMocapPosXy, 0x7FCu, false});  // 0x110..0x113
  }
  if (own_frames) {
    f.push_back({dc::message_id(0, dc::kRawCommandTypeId, node_id), kOneSourceMask, true});
    f.push_back({dc::message_id(0, dc::kNodeStatusTypeId, node_id), kOneSourceMask, true});
    if (real_sensors) f.push_back({kTickDoneId, 0x7FF, false});
  }
  return f;
}

std::vector<Filter> plant_filters(bool own_frames) {
  std::vector<Filter> f;
  f.push_back({dc::message_id(0, dc::kRawCommandTypeId, 0), kAnySourceMask, true});
  f.push_back({dc::message_id(0, dc::kNodeStatusTypeId, 0), kAnySourceMask, true});
  f.push_back({kTickDoneId, 0x7FF, false});  // from windhover-faultproxy, lockstep
  if (own_frames) add_sensor_and_truth(f);
  return f;
}

}  // namespace windhover::tools
