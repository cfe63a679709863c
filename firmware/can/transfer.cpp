#include "firmware/can/transfer.hpp"

namespace windhover::can::dronecan {
namespace {

constexpr std::uint32_t kServiceBit = 0x80u;
constexpr std::uint8_t kTailTidMask = 0x1Fu;

bool session_timed_out(const RxSession& s, std::uint64_t now_us) noexcept {
  // Unsigned on purpose: a receive time before the start (a clock that went back) wraps to a
  // huge elapsed time and counts as timed out, as in libcanard.
  return now_us - s.start_us > kTransferTimeoutUs;
}

/// The recent set after delivering tid: tid and those of the kRecentTransfers - 1 before it.
std::uint32_t remember(std::uint32_t recent, std::uint8_t tid) noexcept {
  std::uint32_t kept = 1u << tid;
  for (unsigned back = 1; back < kRecentTransfers; ++back) {
    const unsigned t = (tid + kTransferIdModulus - back) % kTransferIdModulus;
    kept |= recent & (1u << t);
  }
  return kept;
}

}  // namespace

std::uint16_t crc16_add(std::uint16_t crc, std::span<const std::uint8_t> bytes) noexcept {
  for (const std::uint8_t b : bytes) crc = crc16_add(crc, b);
  return crc;
}

std::uint16_t transfer_crc(std::uint64_t signature,
                           std::span<const std::uint8_t> payload) noexcept {
  return crc16_add(transfer_crc_seed(signature), payload);
}

TxResult encode_transfer(const DataTypeSpec& type, std::uint8_t priority, std::uint8_t source_node,
                         TransferId& tid, std::span<const std::uint8_t> payload,
                         std::span<hal::CanFrame> out) noexcept {
  if (priority > kMaxPriority || source_node < kMinNodeId || source_node > kMaxNodeId) {
    return {TxStatus::kBadArgument, 0};
  }
  if (payload.size() > type.max_payload) return {TxStatus::kPayloadTooLong, 0};
  const std::size_t frames = frames_for_payload(payload.size());
  if (out.size() < frames) return {TxStatus::kOutputTooSmall, 0};

  const std::uint32_t id = message_id(priority, type.id, source_node);
  const std::uint8_t t = tid.value();
  if (payload.size() <= kFramePayload) {
    hal::CanFrame& f = out[0];
    f = hal::CanFrame{};
    f.id = id;
    f.extended = true;
    for (std::size_t i = 0; i < payload.size(); ++i) f.data[i] = payload[i];
    f.data[payload.size()] = static_cast<std::uint8_t>(kTailStart | kTailEnd | t);
    f.len = static_cast<std::uint8_t>(payload.size() + 1u);
    tid.take();
    return {TxStatus::kOk, 1};
  }

  // The byte stream CRC (low byte first) + payload, cut into 7-byte pieces.
  const std::uint16_t crc = transfer_crc(type.signature, payload);
  const std::size_t total = payload.size() + kTransferCrcBytes;
  std::size_t k = 0;  // position in the stream
  for (std::size_t fi = 0; fi < frames; ++fi) {
    hal::CanFrame& f = out[fi];
    f = hal::CanFrame{};
    f.id = id;
    f.extended = true;
    const std::size_t left = total - k;
    const std::size_t chunk = left < kFramePayload ? left : kFramePayload;
    for (std::size_t i = 0; i < chunk; ++i, ++k) {
      f.data[i] = k == 0   ? static_cast<std::uint8_t>(crc & 0xFFu)
                  : k == 1 ? static_cast<std::uint8_t>(crc >> 8)
                           : payload[k - kTransferCrcBytes];
    }
    std::uint8_t tail = t;
    if (fi == 0) tail = static_cast<std::uint8_t>(tail | kTailStart);
    if (fi + 1u == frames) tail = static_cast<std::uint8_t>(tail | kTailEnd);
    if ((fi & 1u) != 0) tail = static_cast<std::uint8_t>(tail | kTailToggle);
    f.data[chunk] = tail;
    f.len = static_cast<std::uint8_t>(chunk + 1u);
  }
  tid.take();
  return {TxStatus::kOk, frames};
}

std::uint32_t RxCounters::total_frames() const noexcept {
  std::uint32_t sum = 0;
  for (const std::uint32_t n : frames) sum += n;
  return sum;
}

ReassemblerCore::ReassemblerCore(std::span<const DataTypeSpec> accepted,
                                 std::span<RxSession> sessions, std::span<std::uint8_t> buffers,
                                 std::size_t buffer_per_session) noexcept
    : accepted_(accepted),
      sessions_(sessions),
      buffers_(buffers),
      buffer_per_session_(buffer_per_session) {}

std::size_t ReassemblerCore::sessions_in_use() const noexcept {
  std::size_t n = 0;
  for (const RxSession& s : sessions_) n += s.used ? 1u : 0u;
  return n;
}

std::span<std::uint8_t> ReassemblerCore::buffer_of(const RxSession& s) noexcept {
  const auto index = static_cast<std::size_t>(&s - sessions_.data());
  return buffers_.subspan(index * buffer_per_session_, buffer_per_session_);
}

void ReassemblerCore::drop(RxSession& s) noexcept {
  s.in_progress = false;
  s.length = 0;
}

RxSession* ReassemblerCore::find_or_take(std::uint16_t type_id, std::uint8_t source, bool start,
                                         std::uint64_t now_us, std::size_t spec_index) noexcept {
  for (RxSession& s : sessions_) {
    if (s.used && s.data_type_id == type_id && s.source_node == source) return &s;
  }
  if (!start) return nullptr;
  RxSession* slot = nullptr;
  for (RxSession& s : sessions_) {
    if (!s.used) {
      slot = &s;
      break;
    }
  }
  if (slot == nullptr) {
    for (RxSession& s : sessions_) {
      if (session_timed_out(s, now_us)) {
        slot = &s;
        break;
      }
    }
  }
  if (slot == nullptr) return nullptr;
  if (slot->used && slot->in_progress) ++counters_.dropped_by_timeout;
  *slot = RxSession{};
  slot->used = true;
  slot->data_type_id = type_id;
  slot->source_node = source;
  slot->spec_index = static_cast<std::uint8_t>(spec_index);
  // A fresh session has no history: its first start frame is taken whatever its transfer ID.
  slot->start_us = now_us - kTransferTimeoutUs - 1u;
  return slot;
}

RxOutcome ReassemblerCore::push(const hal::CanFrame& frame, std::uint64_t rx_time_us) noexcept {
  const RxOutcome o = handle(frame, rx_time_us);
  ++counters_.frames[static_cast<std::size_t>(o)];
  return o;
}

RxOutcome ReassemblerCore::handle(const hal::CanFrame& frame, std::uint64_t now_us) noexcept {
  if (!frame.extended || frame.remote || frame.error || frame.len < 1 || frame.len > 8) {
    return RxOutcome::kNotDroneCan;
  }
  if ((frame.id & kServiceBit) != 0) return RxOutcome::kServiceFrame;
  const auto source = static_cast<std::uint8_t>(frame.id & 0x7Fu);
  if (source == 0) return RxOutcome::kAnonymous;
  const auto type_id = static_cast<std::uint16_t>((frame.id >> 8) & 0xFFFFu);
  std::size_t spec_index = accepted_.size();
  for (std::size_t i = 0; i < accepted_.size(); ++i) {
    if (accepted_[i].id == type_id) {
      spec_index = i;
      break;
    }
  }
  if (spec_index == accepted_.size()) return RxOutcome::kNotWanted;
  const DataTypeSpec& spec = accepted_[spec_index];
  const std::size_t limit =
      spec.max_payload < buffer_per_session_ ? spec.max_payload : buffer_per_session_;

  const std::uint8_t tail = frame.data[frame.len - 1u];
  const bool sot = (tail & kTailStart) != 0;
  const bool eot = (tail & kTailEnd) != 0;
  const std::uint8_t toggle = (tail & kTailToggle) != 0 ? 1u : 0u;
  const auto tid = static_cast<std::uint8_t>(tail & kTailTidMask);
  const std::size_t data_len = frame.len - 1u;

  // Frame-local checks of a start frame come first, so that a bad one changes no session.
  if (sot) {
    if (toggle != 0) return RxOutcome::kWrongToggle;
    if (eot && data_len > limit) return RxOutcome::kPayloadTooLong;
    if (!eot && frame.len != 8) return RxOutcome::kMalformed;
  }

  RxSession* s = find_or_take(type_id, source, sot, now_us, spec_index);
  if (s == nullptr) return sot ? RxOutcome::kNoSession : RxOutcome::kMissedStart;
  const bool timed_out = session_timed_out(*s, now_us);
  const std::span<std::uint8_t> buf = buffer_of(*s);

  if (!sot) {
    if (!s->in_progress) return RxOutcome::kMissedStart;
    if (timed_out) {
      drop(*s);
      ++counters_.dropped_by_timeout;
      return RxOutcome::kTimedOut;
    }
    if (frame == s->last_frame) return RxOutcome::kDuplicateFrame;
    if (tid != s->transfer_id) return RxOutcome::kUnexpectedTid;
    if (toggle != s->next_toggle) {
      drop(*s);
      ++counters_.dropped_by_error;
      return RxOutcome::kWrongToggle;
    }
    if ((!eot && frame.len != 8) || (eot && data_len == 0)) {
      drop(*s);
      ++counters_.dropped_by_error;
      return RxOutcome::kMalformed;
    }
    if (s->length + data_len > limit) {
      drop(*s);
      ++counters_.dropped_by_error;
      return RxOutcome::kPayloadTooLong;
    }
    for (std::size_t i = 0; i < data_len; ++i) buf[s->length + i] = frame.data[i];
    s->running_crc =
        crc16_add(s->running_crc, std::span<const std::uint8_t>(frame.data.data(), data_len));
    s->length = static_cast<std::uint16_t>(s->length + data_len);
    s->next_toggle ^= 1u;
    s->last_frame = frame;
    if (!eot) return RxOutcome::kInProgress;
    s->in_progress = false;
    if (s->running_crc != s->expected_crc) return RxOutcome::kCrcMismatch;
    s->recent_tids = remember(s->recent_tids, tid);
    transfer_ =
        RxTransfer{type_id,     source, static_cast<std::uint8_t>((frame.id >> 24) & 0x1Fu), tid,
                   s->start_us, now_us, std::span<const std::uint8_t>(buf.data(), s->length)};
    return RxOutcome::kTransferComplete;
  }

  // A start frame. A repeat (of this transfer's start, or of a recent transfer) is refused
  // before anything is dropped: a stale frame must not cost the transfer in progress.
  if (timed_out) s->recent_tids = 0;
  if (s->in_progress && !timed_out && frame == s->last_frame) return RxOutcome::kDuplicateFrame;
  if ((s->recent_tids & (1u << tid)) != 0) return RxOutcome::kUnexpectedTid;
  if (s->in_progress) {
    drop(*s);
    if (timed_out) {
      ++counters_.dropped_by_timeout;
    } else {
      ++counters_.dropped_by_restart;
    }
  }

  s->start_us = now_us;
  s->transfer_id = tid;
  if (eot) {
    for (std::size_t i = 0; i < data_len; ++i) buf[i] = frame.data[i];
    s->length = static_cast<std::uint16_t>(data_len);
    s->recent_tids = remember(s->recent_tids, tid);
    transfer_ =
        RxTransfer{type_id, source, static_cast<std::uint8_t>((frame.id >> 24) & 0x1Fu), tid,
                   now_us,  now_us, std::span<const std::uint8_t>(buf.data(), data_len)};
    return RxOutcome::kTransferComplete;
  }
  // First frame of a multi-frame transfer: CRC (low byte first), then 5 payload bytes.
  s->expected_crc = static_cast<std::uint16_t>(frame.data[0] | (frame.data[1] << 8));
  const std::span<const std::uint8_t> first(frame.data.data() + kTransferCrcBytes,
                                            kFramePayload - kTransferCrcBytes);
  if (first.size() > limit) return RxOutcome::kPayloadTooLong;
  for (std::size_t i = 0; i < first.size(); ++i) buf[i] = first[i];
  s->running_crc = crc16_add(transfer_crc_seed(accepted_[s->spec_index].signature), first);
  s->length = static_cast<std::uint16_t>(first.size());
  s->in_progress = true;
  s->next_toggle = 1;
  s->last_frame = frame;
  return RxOutcome::kInProgress;
}

}  // namespace windhover::can::dronecan
