// DroneCAN (UAVCAN v0) single-frame message transfers: the rotor command the flight task sends
// to the ESCs (uavcan.equipment.esc.RawCommand) and the node heartbeat
// (uavcan.protocol.NodeStatus).
//
// Frame layout (UAVCAN v0 specification, "CAN bus transport layer"): 29-bit ID
//   priority(5) << 24 | type_id(16) << 8 | service(1) = 0 << 7 | source_node(7),
// payload bits packed back to back per the DSDL rules, then one tail byte
//   start(bit 7) | end(bit 6) | toggle(bit 5) | transfer_id(bits 0..4);
// a single-frame transfer has start = end = 1, toggle = 0, i.e. 0xC0 | transfer_id.
// Multi-frame transfers (payload > 7 bytes) are not supported.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/can_frame.hpp"

namespace windhover::can::dronecan {

inline constexpr std::uint16_t kRawCommandTypeId = 1030;  ///< uavcan.equipment.esc.RawCommand
inline constexpr std::uint16_t kNodeStatusTypeId = 341;   ///< uavcan.protocol.NodeStatus
inline constexpr std::uint8_t kMaxPriority = 31;          ///< 0 is the highest priority
inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;
inline constexpr std::uint8_t kTransferIdModulus = 32;
inline constexpr std::uint8_t kTailStart = 0x80;
inline constexpr std::uint8_t kTailEnd = 0x40;
inline constexpr std::uint8_t kTailToggle = 0x20;
inline constexpr std::size_t kMaxSingleFramePayload = 7;  ///< bytes before the tail byte

inline constexpr std::int16_t kRawCommandMin = -8192;  ///< int14
inline constexpr std::int16_t kRawCommandMax = 8191;
/// RawCommand commands that fit one frame: floor(8 * 7 / 14).
inline constexpr std::size_t kMaxRawCommandsPerFrame = 4;

/// 29-bit ID of a broadcast message frame.
constexpr std::uint32_t message_id(std::uint8_t priority, std::uint16_t type_id,
                                   std::uint8_t source_node) noexcept {
  return (static_cast<std::uint32_t>(priority & 0x1Fu) << 24) |
         (static_cast<std::uint32_t>(type_id) << 8) |
         static_cast<std::uint32_t>(source_node & 0x7Fu);
}

/// Transfer ID of one (type, source) pair: 5 bits, wraps 31 -> 0.
class TransferId {
 public:
  constexpr TransferId() noexcept = default;
  constexpr explicit TransferId(std::uint8_t v) noexcept
      : value_(static_cast<std::uint8_t>(v % kTransferIdModulus)) {}
  [[nodiscard]] constexpr std::uint8_t value() const noexcept { return value_; }
  /// Returns the ID to put in the next transfer and advances the counter.
  constexpr std::uint8_t take() noexcept {
    const std::uint8_t v = value_;
    value_ = static_cast<std::uint8_t>((value_ + 1u) % kTransferIdModulus);
    return v;
  }

 private:
  std::uint8_t value_ = 0;
};

enum class Status : std::uint8_t {
  kOk,
  kBadArgument,      ///< encode: priority > 31, node outside 1..127, too many values
  kNotExtended,      ///< decode: standard, remote or error frame
  kServiceFrame,     ///< decode: service (request/response) frame, not a message
  kWrongType,        ///< decode: type ID is not the one asked for
  kAnonymous,        ///< decode: source node 0 (anonymous transfers are not supported)
  kBadTail,          ///< decode: empty frame or tail not start|end with toggle 0
  kBadLength,        ///< decode: payload length wrong for the type
};

/// Fields of the 29-bit ID and tail byte of a received single-frame message.
struct TransferInfo {
  std::uint8_t priority = 0;
  std::uint16_t type_id = 0;
  std::uint8_t source_node = 0;
  std::uint8_t transfer_id = 0;
};

// ---- uavcan.equipment.esc.RawCommand (1030) --------------------------------------------------

struct RawCommand {
  std::array<std::int16_t, kMaxRawCommandsPerFrame> cmd{};  ///< int14, -8192..8191
  std::uint8_t count = 0;                                    ///< commands in use, 0..4
};

/// Packs count int14 commands (tail-array optimisation: no length prefix) into out.
/// Values outside int14 are not encodable: returns 0 bytes written and kBadArgument.
/// Otherwise returns the payload size ceil(14 * count / 8).
struct PackResult {
  Status status;
  std::size_t bytes;
};
PackResult pack_raw_command_payload(std::span<const std::int16_t> cmd,
                                    std::span<std::uint8_t, kMaxSingleFramePayload> out) noexcept;

/// Builds the frame: extended ID, payload, tail 0xC0 | (transfer_id & 31). DLC = payload + 1.
Status encode_raw_command(std::span<const std::int16_t> cmd, std::uint8_t priority,
                          std::uint8_t source_node, std::uint8_t transfer_id,
                          hal::CanFrame& out) noexcept;

/// Decodes a RawCommand frame; count = floor(8 * payload_bytes / 14). out and info are written
/// only on kOk.
Status decode_raw_command(const hal::CanFrame& frame, RawCommand& out,
                          TransferInfo& info) noexcept;

// ---- uavcan.protocol.NodeStatus (341) --------------------------------------------------------

enum class Health : std::uint8_t { kOk = 0, kWarning = 1, kError = 2, kCritical = 3 };
enum class Mode : std::uint8_t {
  kOperational = 0,
  kInitialization = 1,
  kMaintenance = 2,
  kSoftwareUpdate = 3,
  kOffline = 7,
};

struct NodeStatus {
  std::uint32_t uptime_sec = 0;
  std::uint8_t health = 0;    ///< 2 bits, see Health
  std::uint8_t mode = 0;      ///< 3 bits, see Mode
  std::uint8_t sub_mode = 0;  ///< 3 bits
  std::uint16_t vendor_specific_status_code = 0;
};

inline constexpr std::size_t kNodeStatusPayload = 7;

/// kBadArgument when health > 3, mode > 7 or sub_mode > 7 (nothing silently masked).
Status encode_node_status(const NodeStatus& status, std::uint8_t priority,
                          std::uint8_t source_node, std::uint8_t transfer_id,
                          hal::CanFrame& out) noexcept;
Status decode_node_status(const hal::CanFrame& frame, NodeStatus& out,
                          TransferInfo& info) noexcept;

// ---- Common pieces (exposed for tests and for other message types) ----------------------------

/// Checks everything but the payload of a single-frame message of type_id and fills info.
Status check_single_frame(const hal::CanFrame& frame, std::uint16_t type_id,
                          TransferInfo& info) noexcept;

}  // namespace windhover::can::dronecan
