#include "hal/slcan/slcan_codec.hpp"

#include "hal/hex.hpp"

namespace windhover::hal::slcan {

namespace {

constexpr char kHex[] = "0123456789ABCDEF";

}  // namespace

std::size_t encode(const CanFrame& f, LineBuffer& out) noexcept {
  if (f.error || f.len > 8) return 0;
  if (f.extended ? f.id > CanFrame::kMaxExtId : f.id > CanFrame::kMaxStdId) return 0;
  std::size_t n = 0;
  out[n++] = f.remote ? (f.extended ? 'R' : 'r') : (f.extended ? 'T' : 't');
  const int id_digits = f.extended ? 8 : 3;
  for (int i = id_digits - 1; i >= 0; --i) out[n++] = kHex[(f.id >> (4 * i)) & 0xFu];
  out[n++] = static_cast<char>('0' + f.len);
  if (!f.remote) {
    for (std::uint8_t i = 0; i < f.len; ++i) {
      out[n++] = kHex[f.data[i] >> 4];
      out[n++] = kHex[f.data[i] & 0xFu];
    }
  }
  out[n++] = '\r';
  return n;
}

std::string_view describe(DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kNotAFrame: return "not a frame command (t, T, r, R)";
    case DecodeStatus::kBadLength: return "line length does not match its DLC";
    case DecodeStatus::kBadHex: return "not a hex digit";
    case DecodeStatus::kBadId: return "identifier out of range";
    case DecodeStatus::kBadDlc: return "DLC above 8";
  }
  return "unknown";
}

DecodeStatus decode(std::string_view line, CanFrame& out) noexcept {
  if (line.empty()) return DecodeStatus::kNotAFrame;
  const char kind = line[0];
  if (kind != 't' && kind != 'T' && kind != 'r' && kind != 'R') return DecodeStatus::kNotAFrame;
  const bool extended = kind == 'T' || kind == 'R';
  const bool remote = kind == 'r' || kind == 'R';
  const std::size_t id_digits = extended ? 8 : 3;
  if (line.size() < 1 + id_digits + 1) return DecodeStatus::kBadLength;
  std::uint32_t id = 0;
  // Views by pointer and length (substr may throw); the lengths are checked above.
  if (!parse_hex({line.data() + 1, id_digits}, id)) return DecodeStatus::kBadHex;
  if (id > (extended ? CanFrame::kMaxExtId : CanFrame::kMaxStdId)) return DecodeStatus::kBadId;
  const char dlc_char = line[1 + id_digits];
  const int dlc = hex_value(dlc_char);
  if (dlc < 0) return DecodeStatus::kBadHex;
  if (dlc > 8) return DecodeStatus::kBadDlc;
  const std::size_t len = static_cast<std::size_t>(dlc);
  const std::size_t expected = 1 + id_digits + 1 + (remote ? 0 : 2 * len);
  if (line.size() != expected) return DecodeStatus::kBadLength;
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.remote = remote;
  f.len = static_cast<std::uint8_t>(len);
  if (!remote) {
    const char* data = line.data() + 1 + id_digits + 1;
    for (std::size_t i = 0; i < len; ++i) {
      std::uint32_t b = 0;
      if (!parse_hex({data + 2 * i, 2}, b)) return DecodeStatus::kBadHex;
      f.data[i] = static_cast<std::uint8_t>(b);
    }
  }
  out = f;
  return DecodeStatus::kOk;
}

bool LineSplitter::push(char c) noexcept {
  if (c == '\n') return false;
  if (c == '\r') {
    const bool dropped = overflow_;
    if (dropped) ++overlong_;
    done_len_ = dropped ? 0 : len_;
    len_ = 0;
    overflow_ = false;
    return !dropped;
  }
  if (len_ >= buf_.size()) {
    overflow_ = true;
    return false;
  }
  buf_[len_++] = c;
  return false;
}

}  // namespace windhover::hal::slcan
