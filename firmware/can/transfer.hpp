// DroneCAN (UAVCAN v0) transfers of any length over classic CAN: the multi-frame transmit
// and the receive side's reassembly, fixed-size and heap-free. The layout of one message
// frame is the one of dronecan.hpp (29-bit ID, tail byte start|end|toggle|transfer ID).
//
// Transmit (libcanard canard.c, enqueueTxFrames): a payload of at most 7 bytes is one frame,
// tail 0xC0 | tid, no CRC. A longer one is cut into frames of 7 data bytes + tail, the last
// frame holding the rest (1..7 bytes); the first frame starts with the transfer CRC,
// low byte first: CRC-16-CCITT (poly 0x1021, init 0xFFFF, no reflection, no final XOR) over
// the data type signature (8 bytes, little-endian) and then the payload. The toggle bit is 0
// in the first frame and alternates; start is set in the first, end in the last frame.
//
// Receive: Reassembler keeps Sessions sessions, one per (data type ID, source node, transfer
// kind); only message transfers of the data types it was given are taken (service and
// anonymous frames are counted and ignored). Every frame pushed ends in exactly one
// RxOutcome, counted; a transfer is delivered only when every frame of it arrived in order,
// its toggles alternate, its transfer ID is the one of its start frame, and its CRC matches.
// The rules, where they differ from libcanard's canardHandleRxFrame, are stricter:
//   - every frame of a multi-frame transfer but the last carries 8 bytes, the last at least
//     one payload byte (what every DroneCAN sender transmits): kMalformed otherwise;
//   - a single-frame transfer must have toggle 0 (kWrongToggle);
//   - a start frame repeating the transfer ID of one of the last kRecentTransfers transfers
//     delivered on the session within the timeout is a repeat (kUnexpectedTid), for
//     single-frame transfers too (libcanard only refuses the last one, and only multi-frame):
//     a repeated or reordered old transfer is not delivered twice. The price: after an outage
//     of 29..32 transfers shorter than the timeout, up to 4 new transfers whose IDs fall in that
//     window are refused;
//   - a frame equal to the last one accepted into the transfer in progress is a duplicate
//     (kDuplicateFrame) and changes nothing; any other frame with the wrong toggle means
//     frames were lost or reordered: the transfer is dropped (kWrongToggle);
//   - the payload may not exceed the data type's largest (kPayloadTooLong, transfer dropped).
// Timeout (libcanard TRANSFER_TIMEOUT_USEC, 2 s): a session whose transfer started more than
// 2 s before a frame's receive time (or after it: a clock that went back) has timed out. A
// continuation frame then is kTimedOut and its transfer dropped; a start frame begins afresh
// with any transfer ID; a timed-out session may be taken by a new (type, source) key.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "firmware/can/dronecan.hpp"
#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"  // ReceivedFrame

namespace windhover::can::dronecan {

inline constexpr std::uint64_t kTransferTimeoutUs = 2'000'000;  ///< libcanard's 2 s
inline constexpr std::size_t kFramePayload = 7;                 ///< data bytes before the tail
inline constexpr std::size_t kTransferCrcBytes = 2;
inline constexpr unsigned kRecentTransfers = 4;  ///< transfer IDs remembered per session

/// A data type a node sends or accepts: its ID, DSDL signature and largest payload [bytes].
struct DataTypeSpec {
  std::uint16_t id = 0;
  std::uint64_t signature = 0;
  std::uint16_t max_payload = 0;
};

// ---- Transfer CRC ---------------------------------------------------------------------------

/// One byte into CRC-16-CCITT (poly 0x1021, MSB first).
constexpr std::uint16_t crc16_add(std::uint16_t crc, std::uint8_t byte) noexcept {
  unsigned c = crc ^ (static_cast<unsigned>(byte) << 8);
  for (int bit = 0; bit < 8; ++bit) c = (c & 0x8000u) != 0 ? (c << 1) ^ 0x1021u : c << 1;
  return static_cast<std::uint16_t>(c & 0xFFFFu);
}
inline constexpr std::uint16_t kCrc16Init = 0xFFFF;
/// The CRC state after the 8 signature bytes, least significant first: every transfer of the
/// type continues from here.
constexpr std::uint16_t transfer_crc_seed(std::uint64_t signature) noexcept {
  std::uint16_t crc = kCrc16Init;
  for (unsigned shift = 0; shift < 64; shift += 8) {
    crc = crc16_add(crc, static_cast<std::uint8_t>(signature >> shift));
  }
  return crc;
}
/// crc continued over bytes.
std::uint16_t crc16_add(std::uint16_t crc, std::span<const std::uint8_t> bytes) noexcept;
/// The CRC a multi-frame transfer of this payload carries.
std::uint16_t transfer_crc(std::uint64_t signature, std::span<const std::uint8_t> payload) noexcept;

// ---- Transmit -------------------------------------------------------------------------------

/// Frames a transfer of payload_bytes takes on classic CAN.
constexpr std::size_t frames_for_payload(std::size_t payload_bytes) noexcept {
  return payload_bytes <= kFramePayload
             ? 1u
             : (payload_bytes + kTransferCrcBytes + kFramePayload - 1u) / kFramePayload;
}

enum class TxStatus : std::uint8_t {
  kOk,
  kBadArgument,     ///< priority > 31 or source node outside 1..127
  kPayloadTooLong,  ///< more than the data type's max_payload
  kOutputTooSmall,  ///< out holds fewer frames than frames_for_payload(payload.size())
  kBadMessage,      ///< a typed encoder refused the message (sensor_messages.hpp)
};

struct TxResult {
  TxStatus status = TxStatus::kOk;
  std::size_t frames = 0;  ///< frames written to the front of out (0 unless kOk)
};

/// Writes the transfer's frames to the front of out and advances tid, or, on any refusal,
/// writes nothing and leaves tid as it was.
TxResult encode_transfer(const DataTypeSpec& type, std::uint8_t priority, std::uint8_t source_node,
                         TransferId& tid, std::span<const std::uint8_t> payload,
                         std::span<hal::CanFrame> out) noexcept;

// ---- Receive --------------------------------------------------------------------------------

/// What became of one frame pushed into the reassembler.
enum class RxOutcome : std::uint8_t {
  kTransferComplete,  ///< the frame completed a transfer: transfer() holds it
  kInProgress,        ///< accepted into a multi-frame transfer
  kNotDroneCan,       ///< standard-ID, remote or error frame, or no data
  kServiceFrame,      ///< a service request/response: not handled here
  kAnonymous,         ///< source node 0
  kNotWanted,         ///< data type not among the accepted ones
  kNoSession,         ///< every session is busy with a live transfer of another key
  kMissedStart,       ///< continuation frame with no transfer in progress
  kWrongToggle,       ///< toggle out of sequence (the transfer in progress is dropped)
  kDuplicateFrame,    ///< a repeat of the last frame accepted: ignored
  kUnexpectedTid,     ///< transfer ID not the one in progress, or a repeated transfer
  kMalformed,         ///< non-final frame shorter than 8 bytes, final frame without payload
  kPayloadTooLong,    ///< more payload than the data type allows (transfer dropped)
  kCrcMismatch,       ///< the completed transfer's CRC is wrong (not delivered)
  kTimedOut,          ///< continuation frame more than 2 s after its transfer started
};
inline constexpr std::size_t kRxOutcomeCount = 15;

/// Per-outcome frame counts (they sum to the frames pushed), and transfers dropped unfinished.
struct RxCounters {
  std::array<std::uint32_t, kRxOutcomeCount> frames{};
  std::uint32_t dropped_by_restart = 0;  ///< in progress when a new start frame came
  std::uint32_t dropped_by_timeout = 0;  ///< in progress when the session timed out
  std::uint32_t dropped_by_error = 0;    ///< wrong toggle, malformed or overlong frame
  [[nodiscard]] std::uint32_t operator[](RxOutcome o) const noexcept {
    return frames[static_cast<std::size_t>(o)];
  }
  [[nodiscard]] std::uint32_t total_frames() const noexcept;
};

/// A complete transfer. payload points into the reassembler and stays valid until the next
/// push().
struct RxTransfer {
  std::uint16_t data_type_id = 0;
  std::uint8_t source_node = 0;
  std::uint8_t priority = 0;
  std::uint8_t transfer_id = 0;
  std::uint64_t first_frame_us = 0;  ///< receive time of the start frame
  std::uint64_t last_frame_us = 0;   ///< receive time of the end frame
  std::span<const std::uint8_t> payload;
};

/// The state of one (data type, source node) key. Public so that the size-erased core can
/// work on the storage the Reassembler template owns.
struct RxSession {
  std::uint64_t start_us = 0;  ///< receive time of the last start frame
  std::uint16_t data_type_id = 0;
  std::uint16_t length = 0;  ///< payload bytes gathered
  std::uint16_t expected_crc = 0;
  std::uint16_t running_crc = 0;
  std::uint8_t source_node = 0;
  std::uint32_t recent_tids = 0;  ///< bit t: transfer ID t among the last delivered
  std::uint8_t transfer_id = 0;   ///< of the transfer in progress / the last started
  std::uint8_t next_toggle = 0;
  std::uint8_t spec_index = 0;
  bool used = false;
  bool in_progress = false;
  hal::CanFrame last_frame{};  ///< the last frame accepted into the transfer
};

/// The reassembly logic over caller-owned storage: sessions.size() sessions, each with
/// buffer_per_session bytes of buffers. Use Reassembler<> below.
class ReassemblerCore {
 public:
  ReassemblerCore(std::span<const DataTypeSpec> accepted, std::span<RxSession> sessions,
                  std::span<std::uint8_t> buffers, std::size_t buffer_per_session) noexcept;
  RxOutcome push(const hal::CanFrame& frame, std::uint64_t rx_time_us) noexcept;
  [[nodiscard]] const RxTransfer& transfer() const noexcept { return transfer_; }
  [[nodiscard]] const RxCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] std::size_t sessions_in_use() const noexcept;

 private:
  RxOutcome handle(const hal::CanFrame& frame, std::uint64_t now_us) noexcept;
  RxSession* find_or_take(std::uint16_t type_id, std::uint8_t source, bool start,
                          std::uint64_t now_us, std::size_t spec_index) noexcept;
  std::span<std::uint8_t> buffer_of(const RxSession& s) noexcept;
  void drop(RxSession& s) noexcept;

  std::span<const DataTypeSpec> accepted_;
  std::span<RxSession> sessions_;
  std::span<std::uint8_t> buffers_;
  std::size_t buffer_per_session_;
  RxTransfer transfer_{};
  RxCounters counters_{};
};

/// Reassembler with Sessions sessions of MaxPayload bytes each; accepted is a table the caller
/// keeps alive (e.g. kSensorDataTypes). Data types with a max_payload above MaxPayload are
/// limited to MaxPayload.
template <std::size_t Sessions, std::size_t MaxPayload>
class Reassembler {
  static_assert(Sessions >= 1 && Sessions <= 255, "sessions are counted in a byte");
  static_assert(MaxPayload >= kFramePayload && MaxPayload <= 0xFFFF, "payload in 16 bits");

 public:
  explicit Reassembler(std::span<const DataTypeSpec> accepted) noexcept
      : core_(accepted, sessions_, buffers_, MaxPayload) {}
  Reassembler(const Reassembler&) = delete;  // the core points into this object
  Reassembler& operator=(const Reassembler&) = delete;

  /// Feeds one received frame with its receive time [us].
  RxOutcome push(const hal::CanFrame& frame, std::uint64_t rx_time_us) noexcept {
    return core_.push(frame, rx_time_us);
  }
  /// The same for a frame as a hal::CanPort hands it over.
  RxOutcome push(const hal::ReceivedFrame& rx) noexcept {
    return core_.push(rx.frame, rx.timestamp_us);
  }
  [[nodiscard]] const RxTransfer& transfer() const noexcept { return core_.transfer(); }
  [[nodiscard]] const RxCounters& counters() const noexcept { return core_.counters(); }
  [[nodiscard]] std::size_t sessions_in_use() const noexcept { return core_.sessions_in_use(); }

 private:
  std::array<RxSession, Sessions> sessions_{};
  std::array<std::uint8_t, Sessions * MaxPayload> buffers_{};
  ReassemblerCore core_;
};

}  // namespace windhover::can::dronecan
