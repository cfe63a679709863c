// libFuzzer target: the DroneCAN decoders the plant's ESCs and the tools apply to every frame
// on the bus (RawCommand 1030, NodeStatus 341; firmware/can/dronecan.hpp).
//
// Input: 4 bytes ID, 1 byte flags (bit 0 extended, 1 remote, 2 error), 1 byte length, up to
// 8 data bytes. Properties: a decoder writes its outputs only on kOk; every decoded command is
// int14 and there are floor(8 * payload / 14) of them; the decoded values encode again to a
// frame that decodes to the same values, transfer fields included.
#include <cstdint>
#include <cstring>

#include "firmware/can/dronecan.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace dc = windhover::can::dronecan;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  windhover::fuzz::Bytes in(data, size);
  windhover::hal::CanFrame f;
  f.id = in.u32();
  const std::uint8_t flags = in.u8();
  f.extended = (flags & 1u) != 0;
  f.remote = (flags & 2u) != 0;
  f.error = (flags & 4u) != 0;
  f.len = in.u8();  // any value: a backend bug could hand over len > 8
  for (auto& b : f.data) b = in.u8();

  // RawCommand: outputs untouched unless kOk.
  dc::RawCommand cmd;
  cmd.cmd = {11, 22, 33, 44};
  cmd.count = 99;
  dc::TransferInfo info;
  info.priority = 77;
  const dc::Status s = dc::decode_raw_command(f, cmd, info);
  if (s != dc::Status::kOk) {
    FUZZ_CHECK(cmd.count == 99 && cmd.cmd[0] == 11 && cmd.cmd[3] == 44 && info.priority == 77);
  } else {
    FUZZ_CHECK(f.extended && !f.remote && !f.error && f.len >= 1 && f.len <= 8);
    FUZZ_CHECK(cmd.count == (8u * (f.len - 1u)) / 14u);
    FUZZ_CHECK(cmd.count <= dc::kMaxRawCommandsPerFrame);
    for (std::uint8_t i = 0; i < cmd.count; ++i) {
      FUZZ_CHECK(cmd.cmd[i] >= dc::kRawCommandMin && cmd.cmd[i] <= dc::kRawCommandMax);
    }
    FUZZ_CHECK(info.type_id == dc::kRawCommandTypeId);
    FUZZ_CHECK(info.source_node >= dc::kMinNodeId && info.source_node <= dc::kMaxNodeId);
    FUZZ_CHECK(info.priority <= dc::kMaxPriority && info.transfer_id < dc::kTransferIdModulus);
    windhover::hal::CanFrame again;
    FUZZ_CHECK(dc::encode_raw_command(std::span<const std::int16_t>(cmd.cmd.data(), cmd.count),
                                      info.priority, info.source_node, info.transfer_id,
                                      again) == dc::Status::kOk);
    dc::RawCommand cmd2;
    dc::TransferInfo info2;
    FUZZ_CHECK(dc::decode_raw_command(again, cmd2, info2) == dc::Status::kOk);
    FUZZ_CHECK(cmd2.count == cmd.count);
    for (std::uint8_t i = 0; i < cmd.count; ++i) FUZZ_CHECK(cmd2.cmd[i] == cmd.cmd[i]);
    FUZZ_CHECK(info2.priority == info.priority && info2.source_node == info.source_node &&
               info2.transfer_id == info.transfer_id && info2.type_id == info.type_id);
  }

  // NodeStatus on the same frame.
  dc::NodeStatus ns;
  ns.uptime_sec = 0xDEADBEEF;
  dc::TransferInfo ni;
  if (dc::decode_node_status(f, ns, ni) == dc::Status::kOk) {
    FUZZ_CHECK(ns.health <= 3 && ns.mode <= 7 && ns.sub_mode <= 7);
    FUZZ_CHECK(ni.type_id == dc::kNodeStatusTypeId);
    windhover::hal::CanFrame again;
    FUZZ_CHECK(dc::encode_node_status(ns, ni.priority, ni.source_node, ni.transfer_id, again) ==
               dc::Status::kOk);
    dc::NodeStatus ns2;
    dc::TransferInfo ni2;
    FUZZ_CHECK(dc::decode_node_status(again, ns2, ni2) == dc::Status::kOk);
    FUZZ_CHECK(ns2.uptime_sec == ns.uptime_sec && ns2.health == ns.health &&
               ns2.mode == ns.mode && ns2.sub_mode == ns.sub_mode &&
               ns2.vendor_specific_status_code == ns.vendor_specific_status_code);
  } else {
    FUZZ_CHECK(ns.uptime_sec == 0xDEADBEEF);
  }
  return 0;
}
