#include "tools/lib/io/candump_log.hpp"

#include <limits>
#include <utility>

#include "hal/hex.hpp"

namespace windhover::tools {
namespace {

using hal::hex_value;

constexpr std::uint32_t kCanErrFlag = 0x20000000u;  // linux/can.h CAN_ERR_FLAG
constexpr char kHexUpper[] = "0123456789ABCDEF";

// The characters sscanf's %s (canplayer's field split) stops at: C isspace.
bool is_space(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}
bool is_control(char c) noexcept {
  const auto u = static_cast<unsigned char>(c);
  return u < 0x20 || u == 0x7F;
}
bool is_fd_len(std::size_t n) noexcept {
  return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}
bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }

std::string hex_id(std::uint32_t v, int digits) {
  std::string s(static_cast<std::size_t>(digits), '0');
  for (int i = digits - 1; i >= 0; --i) {
    s[static_cast<std::size_t>(i)] = kHexUpper[v & 0xFu];
    v >>= 4;
  }
  return s;
}

std::string quoted(char c) {
  std::string s = "'";
  if (c >= 0x20 && c < 0x7F) {
    s += c;
  } else {
    s += "\\x";
    s += kHexUpper[(static_cast<unsigned char>(c) >> 4) & 0xFu];
    s += kHexUpper[static_cast<unsigned char>(c) & 0xFu];
  }
  s += "'";
  return s;
}

CandumpParseResult fail(CandumpStatus s, std::size_t index, std::string reason) {
  return {s, index + 1, std::move(reason)};
}

/// Parses the frame token [b, e) of line into rec (frame, len8_dlc, fd fields).
CandumpParseResult parse_frame(std::string_view line, std::size_t b, std::size_t e,
                               CandumpRecord& rec) {
  std::size_t hash = b;
  while (hash < e && line[hash] != '#') ++hash;
  if (hash == e) return fail(CandumpStatus::kMissingHash, b, "frame has no '#' after the ID");
  const std::size_t digits = hash - b;
  std::uint32_t id = 0;
  for (std::size_t i = b; i < hash; ++i) {
    const int v = hex_value(line[i]);
    if (v < 0) return fail(CandumpStatus::kBadId, i, "non-hex character " + quoted(line[i]) + " in ID");
    if (digits <= 8) id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  hal::CanFrame f;
  if (digits == 3) {
    if (id > hal::CanFrame::kMaxStdId) {
      return fail(CandumpStatus::kIdOutOfRange, b, "standard ID 0x" + hex_id(id, 3) + " > 0x7FF");
    }
  } else if (digits == 8) {
    if ((id & kCanErrFlag) != 0) {
      if ((id & ~(kCanErrFlag | hal::CanFrame::kMaxExtId)) != 0) {
        return fail(CandumpStatus::kIdOutOfRange, b, "error frame ID 0x" + hex_id(id, 8) +
                                                         " has bits above CAN_ERR_FLAG set");
      }
      f.error = true;
      id &= hal::CanFrame::kMaxExtId;
    } else if (id > hal::CanFrame::kMaxExtId) {
      return fail(CandumpStatus::kIdOutOfRange, b, "extended ID 0x" + hex_id(id, 8) + " > 0x1FFFFFFF");
    } else {
      f.extended = true;
    }
  } else {
    return fail(CandumpStatus::kBadId, b,
                "ID has " + std::to_string(digits) + " hex digits, expected 3 (standard) or 8 (extended)");
  }
  f.id = id;

  std::size_t p = hash + 1;
  bool fd = false;
  std::uint8_t fd_flags = 0;
  if (p < e && line[p] == '#') {  // CAN FD: '##' then the flags nibble
    if (f.error) return fail(CandumpStatus::kBadFd, p, "an error frame cannot be a CAN FD frame");
    ++p;
    if (p == e) return fail(CandumpStatus::kBadFd, p, "CAN FD frame without its flags nibble after '##'");
    const int v = hex_value(line[p]);
    if (v < 0) {
      return fail(CandumpStatus::kBadFd, p, "CAN FD flags " + quoted(line[p]) + " are not one hex digit");
    }
    fd = true;
    fd_flags = static_cast<std::uint8_t>(v);
    ++p;
  }
  if (!fd && p < e && (line[p] == 'R' || line[p] == 'r')) {
    if (f.error) return fail(CandumpStatus::kBadRemote, p, "an error frame cannot be a remote frame");
    f.remote = true;
    ++p;
    if (p < e) {
      const int v = hex_value(line[p]);
      if (v < 0 || v > 8) {
        return fail(CandumpStatus::kBadRemote, p, "remote frame length " + quoted(line[p]) + " is not 0..8");
      }
      f.len = static_cast<std::uint8_t>(v);
      ++p;
    }
    if (p < e) return fail(CandumpStatus::kBadRemote, p, "unexpected " + quoted(line[p]) + " after remote frame");
    rec.frame = f;
    rec.len8_dlc = 0;
    rec.fd = false;
    return {};
  }
  const std::size_t max_bytes = fd ? kCandumpMaxFdLen : 8;
  std::array<std::uint8_t, kCandumpMaxFdLen> data{};
  std::size_t n = 0;
  std::uint8_t len8_dlc = 0;
  while (p < e) {
    if (!fd && line[p] == '_') {  // candump -8: the raw DLC 9..15 of an 8-byte frame
      if (n != 8) return fail(CandumpStatus::kBadDlc, p, "DLC suffix '_' after " + std::to_string(n) + " bytes, not 8");
      const int v = p + 1 < e ? hex_value(line[p + 1]) : -1;
      if (v < 9) return fail(CandumpStatus::kBadDlc, p + 1, "DLC after '_' must be one hex digit 9..F");
      if (p + 2 < e) {
        return fail(CandumpStatus::kTrailingGarbage, p + 2, "unexpected " + quoted(line[p + 2]) + " after the DLC");
      }
      len8_dlc = static_cast<std::uint8_t>(v);
      break;
    }
    if (line[p] == '.') {  // one optional separator before each byte, as can-utils accepts
      ++p;
      if (p == e) break;
    }
    const int hi = hex_value(line[p]);
    if (hi < 0) return fail(CandumpStatus::kBadHex, p, "non-hex character " + quoted(line[p]) + " in data");
    if (p + 1 == e) return fail(CandumpStatus::kBadHex, p, "odd number of hex digits in data");
    const int lo = hex_value(line[p + 1]);
    if (lo < 0) {
      return fail(CandumpStatus::kBadHex, p + 1, "non-hex character " + quoted(line[p + 1]) + " in data");
    }
    if (n == max_bytes) {
      return fail(CandumpStatus::kTooManyBytes, p,
                  std::string("more than ") + (fd ? "64 data bytes in a CAN FD frame" : "8 data bytes"));
    }
    data[n++] = static_cast<std::uint8_t>((hi << 4) | lo);
    p += 2;
  }
  if (fd) {
    if (!is_fd_len(n)) {
      return fail(CandumpStatus::kBadFd, e - 1,
                  "CAN FD frame of " + std::to_string(n) + " bytes: no DLC gives that length");
    }
    rec.frame = f;
    rec.len8_dlc = 0;
    rec.fd = true;
    rec.fd_flags = fd_flags;
    rec.fd_len = static_cast<std::uint8_t>(n);
    rec.fd_data = data;
    return {};
  }
  f.len = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) f.data[i] = data[i];
  rec.frame = f;
  rec.len8_dlc = len8_dlc;
  rec.fd = false;
  rec.fd_flags = 0;
  rec.fd_len = 0;
  rec.fd_data = {};
  return {};
}

}  // namespace

std::string_view to_string(CandumpStatus s) noexcept {
  switch (s) {
    case CandumpStatus::kOk: return "ok";
    case CandumpStatus::kSkipped: return "skipped";
    case CandumpStatus::kComment: return "comment";
    case CandumpStatus::kNotALogLine: return "not_a_log_line";
    case CandumpStatus::kBadCharacter: return "bad_character";
    case CandumpStatus::kLineTooLong: return "line_too_long";
    case CandumpStatus::kBadTimestamp: return "bad_timestamp";
    case CandumpStatus::kBadInterface: return "bad_interface";
    case CandumpStatus::kMissingFrame: return "missing_frame";
    case CandumpStatus::kMissingHash: return "missing_hash";
    case CandumpStatus::kBadId: return "bad_id";
    case CandumpStatus::kIdOutOfRange: return "id_out_of_range";
    case CandumpStatus::kBadFd: return "bad_fd";
    case CandumpStatus::kBadRemote: return "bad_remote";
    case CandumpStatus::kBadHex: return "bad_hex";
    case CandumpStatus::kTooManyBytes: return "too_many_bytes";
    case CandumpStatus::kBadDlc: return "bad_dlc";
    case CandumpStatus::kTrailingGarbage: return "trailing_garbage";
    case CandumpStatus::kCutShort: return "cut_short";
  }
  return "unknown";
}

bool candump_iface_name_ok(std::string_view name) noexcept {
  if (name.empty() || name.size() > kCandumpMaxIfaceLen) return false;
  for (const char c : name) {
    if (is_space(c) || is_control(c)) return false;  // control covers NUL
  }
  return true;
}

CandumpParseResult parse_candump_line(std::string_view line, CandumpRecord& out,
                                      const CandumpParseOptions& options) {
  if (line.size() > kCandumpMaxLineLen) {
    return fail(CandumpStatus::kLineTooLong, kCandumpMaxLineLen,
                "line of " + std::to_string(line.size()) + " characters, longer than " +
                    std::to_string(kCandumpMaxLineLen));
  }
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '\0') return fail(CandumpStatus::kBadCharacter, i, "NUL byte in the line");
  }
  if (!line.empty() && line.front() == '#') return {CandumpStatus::kComment, 0, {}};
  if (line.empty() || line.front() != '(') {
    if (options.skip_non_log_lines) return {CandumpStatus::kSkipped, 0, {}};
    if (line.empty()) return fail(CandumpStatus::kNotALogLine, 0, "empty line");
    return fail(CandumpStatus::kNotALogLine, 0,
                "line does not start with '(' (it starts with " + quoted(line.front()) + ")");
  }
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (is_control(line[i]) && !is_space(line[i])) {
      return fail(CandumpStatus::kBadCharacter, i, "control character " + quoted(line[i]) + " in the line");
    }
  }
  // (SECONDS.MICROS)
  std::size_t p = 1;
  constexpr std::uint64_t kMaxSeconds =
      (std::numeric_limits<std::uint64_t>::max() - 999999u) / 1000000u;
  std::uint64_t sec = 0;
  const std::size_t sec_begin = p;
  while (p < line.size() && is_digit(line[p])) {
    const auto d = static_cast<std::uint64_t>(line[p] - '0');
    if (sec > (kMaxSeconds - d) / 10u) {
      return fail(CandumpStatus::kBadTimestamp, sec_begin, "timestamp seconds too large");
    }
    sec = sec * 10u + d;
    ++p;
  }
  if (p == sec_begin) return fail(CandumpStatus::kBadTimestamp, p, "timestamp has no seconds digits");
  if (p >= line.size() || line[p] != '.') {
    return fail(CandumpStatus::kBadTimestamp, p, "expected '.' after timestamp seconds");
  }
  ++p;
  std::uint64_t usec = 0;
  const std::size_t usec_begin = p;
  while (p < line.size() && is_digit(line[p])) {
    if (p - usec_begin == 6) {
      return fail(CandumpStatus::kBadTimestamp, p, "timestamp needs exactly 6 fractional digits");
    }
    usec = usec * 10u + static_cast<std::uint64_t>(line[p] - '0');
    ++p;
  }
  if (p - usec_begin != 6) {
    return fail(CandumpStatus::kBadTimestamp, p, "timestamp needs exactly 6 fractional digits");
  }
  if (p >= line.size() || line[p] != ')') {
    return fail(CandumpStatus::kBadTimestamp, p, "expected ')' after timestamp");
  }
  ++p;
  // interface
  const std::size_t after_ts = p;
  while (p < line.size() && is_space(line[p])) ++p;
  if (p == after_ts) return fail(CandumpStatus::kBadInterface, p, "expected a space after the timestamp");
  const std::size_t if_begin = p;
  while (p < line.size() && !is_space(line[p])) ++p;
  if (p == if_begin) return fail(CandumpStatus::kBadInterface, p, "missing interface name");
  if (p - if_begin > kCandumpMaxIfaceLen) {
    return fail(CandumpStatus::kBadInterface, if_begin, "interface name longer than 15 characters");
  }
  const std::string_view iface = line.substr(if_begin, p - if_begin);
  if (!candump_iface_name_ok(iface)) {  // unreachable with the checks above; the writer's rule
    return fail(CandumpStatus::kBadInterface, if_begin, "interface name a writer would refuse");
  }
  // frame
  while (p < line.size() && is_space(line[p])) ++p;
  if (p == line.size()) {
    return fail(CandumpStatus::kMissingFrame, p, "no frame after the interface name");
  }
  const std::size_t fr_begin = p;
  while (p < line.size() && !is_space(line[p])) ++p;
  CandumpRecord rec;
  CandumpParseResult r = parse_frame(line, fr_begin, p, rec);
  if (!r.ok()) return r;
  // optional direction token, then nothing
  while (p < line.size() && is_space(line[p])) ++p;
  if (p < line.size() && (line[p] == 'T' || line[p] == 'R') &&
      (p + 1 == line.size() || is_space(line[p + 1]))) {
    ++p;
    while (p < line.size() && is_space(line[p])) ++p;
  }
  if (p < line.size()) {
    return fail(CandumpStatus::kTrailingGarbage, p, "unexpected " + quoted(line[p]) + " after the frame");
  }
  out.timestamp_us = sec * 1000000u + usec;
  out.iface.assign(iface);
  out.frame = rec.frame;
  out.len8_dlc = rec.len8_dlc;
  out.fd = rec.fd;
  out.fd_flags = rec.fd_flags;
  out.fd_len = rec.fd_len;
  out.fd_data = rec.fd_data;
  return {};
}

std::optional<std::string> format_candump_frame(const hal::CanFrame& f) {
  if (f.len > 8) return std::nullopt;
  std::string s;
  s.reserve(9 + 1 + 16);
  if (f.error) {
    if (f.remote || f.id > hal::CanFrame::kMaxExtId) return std::nullopt;
    s = hex_id(f.id | kCanErrFlag, 8);
  } else if (f.extended) {
    if (f.id > hal::CanFrame::kMaxExtId) return std::nullopt;
    s = hex_id(f.id, 8);
  } else {
    if (f.id > hal::CanFrame::kMaxStdId) return std::nullopt;
    s = hex_id(f.id, 3);
  }
  s += '#';
  if (f.remote) {
    s += 'R';
    if (f.len != 0) s += kHexUpper[f.len];
    return s;
  }
  for (std::uint8_t i = 0; i < f.len; ++i) {
    s += kHexUpper[f.data[i] >> 4];
    s += kHexUpper[f.data[i] & 0xFu];
  }
  return s;
}

std::optional<std::string> format_candump_frame(const CandumpRecord& r) {
  if (!r.fd) {
    auto s = format_candump_frame(r.frame);
    if (!s || r.len8_dlc == 0) return s;
    if (r.len8_dlc < 9 || r.len8_dlc > 15 || r.frame.len != 8 || r.frame.remote) return std::nullopt;
    *s += '_';
    *s += kHexUpper[r.len8_dlc];
    return s;
  }
  const hal::CanFrame& f = r.frame;
  if (f.error || f.remote || !is_fd_len(r.fd_len) || r.fd_flags > 0xF) return std::nullopt;
  if (f.id > (f.extended ? hal::CanFrame::kMaxExtId : hal::CanFrame::kMaxStdId)) return std::nullopt;
  std::string s = f.extended ? hex_id(f.id, 8) : hex_id(f.id, 3);
  s += "##";
  s += kHexUpper[r.fd_flags];
  for (std::uint8_t i = 0; i < r.fd_len; ++i) {
    s += kHexUpper[r.fd_data[i] >> 4];
    s += kHexUpper[r.fd_data[i] & 0xFu];
  }
  return s;
}

namespace {
std::optional<std::string> make_line(std::uint64_t timestamp_us, std::string_view iface,
                                     const std::optional<std::string>& fr) {
  if (!candump_iface_name_ok(iface) || !fr) return std::nullopt;
  // "(%010lu.%06lu) " without printf: seconds zero-padded to at least 10 digits.
  std::string sec = std::to_string(timestamp_us / 1000000u);
  if (sec.size() < 10) sec.insert(0, 10 - sec.size(), '0');
  std::string usec = std::to_string(timestamp_us % 1000000u);
  usec.insert(0, 6 - usec.size(), '0');
  std::string line;
  line.reserve(1 + sec.size() + 1 + 6 + 2 + iface.size() + 1 + fr->size());
  line += '(';
  line += sec;
  line += '.';
  line += usec;
  line += ") ";
  line += iface;
  line += ' ';
  line += *fr;
  return line;
}
}  // namespace

std::optional<std::string> format_candump_line(std::uint64_t timestamp_us, std::string_view iface,
                                               const hal::CanFrame& frame) {
  return make_line(timestamp_us, iface, format_candump_frame(frame));
}

std::optional<std::string> format_candump_line(const CandumpRecord& record) {
  return make_line(record.timestamp_us, record.iface, format_candump_frame(record));
}

bool CandumpWriter::write(std::uint64_t timestamp_us, std::string_view iface,
                          const hal::CanFrame& frame) {
  const auto line = format_candump_line(timestamp_us, iface, frame);
  if (!line) return false;
  os_ << *line << '\n';
  ++lines_;
  return true;
}

bool CandumpWriter::write(const CandumpRecord& record) {
  const auto line = format_candump_line(record);
  if (!line) return false;
  os_ << *line << '\n';
  ++lines_;
  return true;
}

bool CandumpWriter::write_comment(std::string_view text) {
  if (text.size() + 2 > kCandumpMaxLineLen) return false;
  for (const char c : text) {
    if (c == '\n' || c == '\r' || c == '\0') return false;
  }
  os_ << "# " << text << '\n';
  ++lines_;
  return true;
}

std::string CandumpError::to_string() const {
  std::string s = "line " + std::to_string(line);
  if (column != 0) s += ", column " + std::to_string(column);
  s += ": ";
  s += windhover::tools::to_string(status);
  if (!reason.empty()) s += ": " + reason;
  return s;
}

CandumpReader::LineRead CandumpReader::read_line() {
  line_.clear();
  std::streambuf* sb = is_.rdbuf();
  if (sb == nullptr || !is_.good()) return LineRead::kEof;
  bool too_long = false;
  bool any = false;
  for (;;) {
    const int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      is_.setstate(std::ios::eofbit);
      if (!any) return LineRead::kEof;
      return LineRead::kPartial;
    }
    any = true;
    if (c == '\n') return too_long ? LineRead::kTooLong : LineRead::kLine;
    if (line_.size() <= kCandumpMaxLineLen) {
      line_ += static_cast<char>(c);
    } else {
      too_long = true;  // keep reading to the end of the line, keep nothing more
    }
  }
}

CandumpReader::Result CandumpReader::next(CandumpRecord& out, CandumpError& error) {
  for (;;) {
    const LineRead lr = read_line();
    if (lr == LineRead::kEof) return Result::kEof;
    ++line_no_;
    if (lr == LineRead::kPartial) {
      truncated_ = true;
      truncation_ = {line_no_, line_.size() + 1, CandumpStatus::kCutShort,
                     "the last line (" + std::to_string(line_.size()) +
                         " characters) has no newline: the log was cut, the line is ignored"};
      return Result::kEof;
    }
    if (lr == LineRead::kTooLong) {
      error = {line_no_, kCandumpMaxLineLen + 1, CandumpStatus::kLineTooLong,
               "line longer than " + std::to_string(kCandumpMaxLineLen) + " characters"};
      return Result::kError;
    }
    CandumpRecord rec;
    const CandumpParseResult r = parse_candump_line(line_, rec, options_);
    if (r.status == CandumpStatus::kSkipped) continue;
    if (r.status == CandumpStatus::kComment) {
      if (comments_.size() < 64) {
        std::string_view text(line_);
        text.remove_prefix(1);
        while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
        while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
        comments_.emplace_back(text);
      }
      continue;
    }
    if (!r.ok()) {
      error = {line_no_, r.column, r.status, r.reason};
      return Result::kError;
    }
    out = std::move(rec);
    return Result::kRecord;
  }
}

}  // namespace windhover::tools
