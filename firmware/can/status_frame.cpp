#include "firmware/can/status_frame.hpp"

namespace windhover::can {

hal::CanFrame encode_fc_status(const FcStatus& s, AliveCounter counter) noexcept {
  hal::CanFrame f;
  f.id = kIdFcStatus;
  f.len = kE2eFrameLen;
  f.data[1] = counter.value();
  f.data[2] = s.level;
  f.data[3] = s.reason;
  f.data[4] = static_cast<std::uint8_t>(s.transitions & 0xFFu);
  f.data[5] = static_cast<std::uint8_t>(s.transitions >> 8);
  f.data[6] = static_cast<std::uint8_t>(s.at_tick & 0xFFu);
  f.data[7] = static_cast<std::uint8_t>(s.at_tick >> 8);
  f.data[0] = e2e_crc(kIdFcStatus, f.data);
  return f;
}

RxStatus decode_fc_status(const hal::CanFrame& f, FcStatus& out, std::uint8_t& counter) noexcept {
  if (f.extended || f.remote || f.error || f.id != kIdFcStatus) return RxStatus::kUnknownId;
  if (f.len != kE2eFrameLen) return RxStatus::kBadDlc;
  if (e2e_crc(kIdFcStatus, f.data) != f.data[0]) return RxStatus::kBadCrc;
  counter = static_cast<std::uint8_t>(f.data[1] & 0x0Fu);
  if (counter >= AliveCounter::kModulus || (f.data[1] & 0xF0u) != 0) return RxStatus::kMalformed;
  out.level = f.data[2];
  out.reason = f.data[3];
  out.transitions = static_cast<std::uint16_t>(f.data[4] | (f.data[5] << 8));
  out.at_tick = static_cast<std::uint16_t>(f.data[6] | (f.data[7] << 8));
  return RxStatus::kOkFirst;
}

}  // namespace windhover::can
