#include "firmware/can/dronecan.hpp"

#include "firmware/can/dsdl_bits.hpp"

namespace windhover::can::dronecan {
namespace {

constexpr unsigned kInt14Bits = 14;

bool valid_ids(std::uint8_t priority, std::uint8_t source_node) noexcept {
  return priority <= kMaxPriority && source_node >= kMinNodeId && source_node <= kMaxNodeId;
}

std::uint8_t tail_byte(std::uint8_t transfer_id) noexcept {
  return static_cast<std::uint8_t>(kTailStart | kTailEnd | (transfer_id & 0x1Fu));
}

void begin_frame(std::uint8_t priority, std::uint16_t type_id, std::uint8_t source_node,
                 hal::CanFrame& out) noexcept {
  out = hal::CanFrame{};
  out.id = message_id(priority, type_id, source_node);
  out.extended = true;
}

}  // namespace

PackResult pack_raw_command_payload(std::span<const std::int16_t> cmd,
                                    std::span<std::uint8_t, kMaxSingleFramePayload> out) noexcept {
  if (cmd.size() > kMaxRawCommandsPerFrame) return {Status::kBadArgument, 0};
  for (const std::int16_t c : cmd) {
    if (c < kRawCommandMin || c > kRawCommandMax) return {Status::kBadArgument, 0};
  }
  for (std::uint8_t& b : out) b = 0;
  std::size_t bit = 0;
  for (const std::int16_t c : cmd) {
    // Two's complement in 14 bits: the conversion to uint32 is modular, the mask keeps 14 bits.
    const std::uint32_t raw = static_cast<std::uint32_t>(static_cast<std::int32_t>(c)) & 0x3FFFu;
    write_bits32(out, bit, kInt14Bits, raw);
    bit += kInt14Bits;
  }
  return {Status::kOk, (bit + 7u) / 8u};
}

Status encode_raw_command(std::span<const std::int16_t> cmd, std::uint8_t priority,
                          std::uint8_t source_node, std::uint8_t transfer_id,
                          hal::CanFrame& out) noexcept {
  if (!valid_ids(priority, source_node)) return Status::kBadArgument;
  std::array<std::uint8_t, kMaxSingleFramePayload> payload{};
  const PackResult packed = pack_raw_command_payload(cmd, payload);
  if (packed.status != Status::kOk) return packed.status;
  begin_frame(priority, kRawCommandTypeId, source_node, out);
  for (std::size_t i = 0; i < packed.bytes; ++i) out.data[i] = payload[i];
  out.data[packed.bytes] = tail_byte(transfer_id);
  out.len = static_cast<std::uint8_t>(packed.bytes + 1u);
  return Status::kOk;
}

Status check_single_frame(const hal::CanFrame& frame, std::uint16_t type_id,
                          TransferInfo& info) noexcept {
  if (!frame.extended || frame.remote || frame.error) return Status::kNotExtended;
  if ((frame.id & 0x80u) != 0) return Status::kServiceFrame;
  const auto frame_type = static_cast<std::uint16_t>((frame.id >> 8) & 0xFFFFu);
  if (frame_type != type_id) return Status::kWrongType;
  const auto source = static_cast<std::uint8_t>(frame.id & 0x7Fu);
  if (source == 0) return Status::kAnonymous;
  if (frame.len < 1 || frame.len > 8) return Status::kBadTail;
  const std::uint8_t tail = frame.data[frame.len - 1u];
  if ((tail & (kTailStart | kTailEnd | kTailToggle)) != (kTailStart | kTailEnd)) {
    return Status::kBadTail;
  }
  info.priority = static_cast<std::uint8_t>((frame.id >> 24) & 0x1Fu);
  info.type_id = frame_type;
  info.source_node = source;
  info.transfer_id = static_cast<std::uint8_t>(tail & 0x1Fu);
  return Status::kOk;
}

Status decode_raw_command(const hal::CanFrame& frame, RawCommand& out,
                          TransferInfo& info) noexcept {
  TransferInfo ti;
  const Status s = check_single_frame(frame, kRawCommandTypeId, ti);
  if (s != Status::kOk) return s;
  const std::size_t payload_bytes = frame.len - 1u;
  const std::size_t count = (8u * payload_bytes) / kInt14Bits;
  const std::span<const std::uint8_t> payload(frame.data.data(), payload_bytes);
  RawCommand rc;
  rc.count = static_cast<std::uint8_t>(count);
  for (std::size_t i = 0; i < count; ++i) {
    const auto raw = read_bits32(payload, i * kInt14Bits, kInt14Bits);
    // Sign-extend int14 without relying on implementation-defined narrowing.
    const std::int32_t v = static_cast<std::int32_t>(raw) - ((raw & 0x2000u) != 0 ? 0x4000 : 0);
    rc.cmd[i] = static_cast<std::int16_t>(v);
  }
  out = rc;
  info = ti;
  return Status::kOk;
}

Status encode_node_status(const NodeStatus& status, std::uint8_t priority,
                          std::uint8_t source_node, std::uint8_t transfer_id,
                          hal::CanFrame& out) noexcept {
  if (!valid_ids(priority, source_node) || status.health > 3u || status.mode > 7u ||
      status.sub_mode > 7u) {
    return Status::kBadArgument;
  }
  begin_frame(priority, kNodeStatusTypeId, source_node, out);
  const std::span<std::uint8_t> payload(out.data.data(), kNodeStatusPayload);
  write_bits32(payload, 0, 32, status.uptime_sec);
  write_bits32(payload, 32, 2, status.health);
  write_bits32(payload, 34, 3, status.mode);
  write_bits32(payload, 37, 3, status.sub_mode);
  write_bits32(payload, 40, 16, status.vendor_specific_status_code);
  out.data[kNodeStatusPayload] = tail_byte(transfer_id);
  out.len = kNodeStatusPayload + 1u;
  return Status::kOk;
}

Status decode_node_status(const hal::CanFrame& frame, NodeStatus& out,
                          TransferInfo& info) noexcept {
  TransferInfo ti;
  const Status s = check_single_frame(frame, kNodeStatusTypeId, ti);
  if (s != Status::kOk) return s;
  if (frame.len != kNodeStatusPayload + 1u) return Status::kBadLength;
  const std::span<const std::uint8_t> payload(frame.data.data(), kNodeStatusPayload);
  NodeStatus ns;
  ns.uptime_sec = read_bits32(payload, 0, 32);
  ns.health = static_cast<std::uint8_t>(read_bits32(payload, 32, 2));
  ns.mode = static_cast<std::uint8_t>(read_bits32(payload, 34, 3));
  ns.sub_mode = static_cast<std::uint8_t>(read_bits32(payload, 37, 3));
  ns.vendor_specific_status_code = static_cast<std::uint16_t>(read_bits32(payload, 40, 16));
  out = ns;
  info = ti;
  return Status::kOk;
}

}  // namespace windhover::can::dronecan
