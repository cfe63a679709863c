// candump log files (can-utils `candump -l` / `candump -L`, read by `canplayer` and python-can),
// host side.
//
// Line format, as can-utils' candump.c writes it in log mode (to a file with -l, to stdout
// with -L; the two are the same text):
//   "(%010ld.%06ld) %*s %s\n": seconds zero-padded to 10, microseconds, the interface
//   right-aligned to the longest name candump listens on, then lib.c's sprint_canframe.
// e.g. `(1702400000.123456) vcan0 123#DEADBEEF`. The frame is `ID#DATA`: 3 uppercase hex digits
// for an 11-bit ID, 8 for a 29-bit ID, 8 with 0x20000000 (CAN_ERR_FLAG) set for an error frame;
// data as uppercase hex pairs without separators; a remote frame is `ID#R` followed by its
// length digit when the length is not 0; a classic frame of 8 bytes whose DLC is 9..15
// (candump -8) ends in `_` and the DLC digit; a CAN FD frame is `ID##F` and 0..64 bytes, F the
// flags nibble (BRS 1, ESI 2, FDF 4: older can-utils write 0..3, newer 4..7). The writer here
// produces exactly that (the interface unpadded, as candump does when it logs one interface).
// Timestamps come from a microsecond count, so output is deterministic.
//
// The reader accepts what can-utils' parser accepts: lowercase hex, one optional `.` before
// each data byte, `R`/`r` with an optional length digit, fields separated by any run of the
// characters sscanf's %s stops at (space, \t, \v, \f, \r, \n), and a trailing ` T` / ` R`
// direction token (python-can's writer appends one to every line). Lines starting with '#'
// are comments (canplayer skips every line not starting with '('; windhover-sim writes its
// scenario there). It is stricter about everything else: every malformed line is reported
// with a status, a 1-based column and a reason, and the output record is only written for a
// valid line. An interface name is valid for the reader exactly when it is for the writer
// (candump_iface_name_ok), so a log read and written again keeps every line.
//
// A log whose last line has no newline was cut (its writer was killed mid-line): CandumpReader
// returns the complete lines before it and reports the cut (truncated()) instead of parsing or
// refusing the partial line.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "hal/can_frame.hpp"

namespace windhover::tools {

inline constexpr std::size_t kCandumpMaxIfaceLen = 15;     ///< IFNAMSIZ - 1
inline constexpr std::size_t kCandumpMaxFdLen = 64;        ///< CANFD_MAX_DLEN
inline constexpr std::size_t kCandumpMaxLineLen = 4096;    ///< longer lines are refused

struct CandumpRecord {
  std::uint64_t timestamp_us = 0;  ///< absolute time [us]
  std::string iface;               ///< e.g. "vcan0"
  /// Classic frames: the frame (error frames: error = true, extended = false, id = class).
  /// CAN FD frames: id and extended only; the payload is in fd_data.
  hal::CanFrame frame;
  std::uint8_t len8_dlc = 0;  ///< classic, 8 bytes: the DLC 9..15 written as `_D`; 0 if none
  bool fd = false;            ///< a CAN FD frame (`ID##F...`)
  std::uint8_t fd_flags = 0;  ///< the flags nibble as written
  std::uint8_t fd_len = 0;    ///< 0..8, 12, 16, 20, 24, 32, 48, 64
  std::array<std::uint8_t, kCandumpMaxFdLen> fd_data{};
};

enum class CandumpStatus : std::uint8_t {
  kOk,
  kSkipped,          ///< line not starting with '(' ignored (lenient mode only)
  kComment,          ///< line starting with '#': a comment, not a frame
  kNotALogLine,      ///< line not starting with '(' (strict mode)
  kBadCharacter,     ///< NUL byte or another control character outside a comment
  kLineTooLong,      ///< longer than kCandumpMaxLineLen characters
  kBadTimestamp,     ///< not (DIGITS.DDDDDD), or too large for a uint64 microsecond count
  kBadInterface,     ///< missing, longer than 15 characters, or a character no name may hold
  kMissingFrame,     ///< nothing after the interface
  kMissingHash,      ///< frame without '#'
  kBadId,            ///< ID not 3 or 8 hex digits
  kIdOutOfRange,     ///< 3-digit ID > 0x7FF, 8-digit ID > 0x1FFFFFFF (without CAN_ERR_FLAG)
  kBadFd,            ///< CAN FD frame without a flags nibble, of a length no DLC gives, or an error frame
  kBadRemote,        ///< remote frame with a length > 8, extra characters, or on an error ID
  kBadHex,           ///< non-hex character or odd number of digits in the data
  kTooManyBytes,     ///< more than 8 data bytes (64 for CAN FD)
  kBadDlc,           ///< `_D` suffix not after 8 bytes, or D not 9..F
  kTrailingGarbage,  ///< anything after the frame other than a ` T` / ` R` token
  kCutShort,         ///< the last line of a file has no newline (reader only)
};

std::string_view to_string(CandumpStatus s) noexcept;

/// The one rule for interface names, shared by reader and writer: 1..15 characters, none of
/// them whitespace (the field separators), NUL or another control character.
[[nodiscard]] bool candump_iface_name_ok(std::string_view name) noexcept;

struct CandumpParseOptions {
  /// canplayer-compatible leniency: lines not starting with '(' (blank lines, candump's
  /// DROPCOUNT notes) give kSkipped instead of kNotALogLine. Comments are kComment either way.
  bool skip_non_log_lines = false;
};

struct CandumpParseResult {
  CandumpStatus status = CandumpStatus::kOk;
  std::size_t column = 0;  ///< 1-based column of the offending character (0 when not relevant)
  std::string reason;      ///< human-readable detail, empty on kOk
  [[nodiscard]] bool ok() const noexcept { return status == CandumpStatus::kOk; }
};

/// Parses one line (without its newline; a trailing '\r' is a separator like any other). out
/// is written only when the result is kOk.
CandumpParseResult parse_candump_line(std::string_view line, CandumpRecord& out,
                                      const CandumpParseOptions& options = {});

/// `ID#DATA` for a classic frame; nullopt when the frame cannot be written (ID out of range for
/// its kind, len > 8, remote error frame).
std::optional<std::string> format_candump_frame(const hal::CanFrame& frame);
/// The frame of a record: classic as format_candump_frame (with its `_D` suffix), FD as
/// `ID##F` + data; nullopt when it cannot be written.
std::optional<std::string> format_candump_frame(const CandumpRecord& record);

/// One log line without the newline; nullopt for an unwritable frame or an interface name
/// candump_iface_name_ok refuses.
std::optional<std::string> format_candump_line(std::uint64_t timestamp_us, std::string_view iface,
                                               const hal::CanFrame& frame);
std::optional<std::string> format_candump_line(const CandumpRecord& record);

/// Writes log lines ('\n'-terminated) to a stream.
class CandumpWriter {
 public:
  explicit CandumpWriter(std::ostream& os) : os_(os) {}
  /// false (and nothing written) when format_candump_line refuses the frame.
  bool write(std::uint64_t timestamp_us, std::string_view iface, const hal::CanFrame& frame);
  bool write(const CandumpRecord& record);
  /// Writes `# text` (a comment canplayer skips); false when text holds a newline or NUL.
  bool write_comment(std::string_view text);
  [[nodiscard]] std::size_t lines_written() const noexcept { return lines_; }

 private:
  std::ostream& os_;
  std::size_t lines_ = 0;
};

/// A parse error located in a file.
struct CandumpError {
  std::size_t line = 0;    ///< 1-based line number
  std::size_t column = 0;  ///< 1-based, 0 when not relevant
  CandumpStatus status = CandumpStatus::kOk;
  std::string reason;
  /// "line L, column C: <status>: <reason>"
  [[nodiscard]] std::string to_string() const;
};

/// Reads records line by line; keeps going after an error if the caller calls next() again.
/// Comment lines are skipped and kept (comments()); a last line without its newline ends the
/// file (kEof) and is reported by truncated() / truncation(), never parsed.
class CandumpReader {
 public:
  enum class Result : std::uint8_t { kRecord, kEof, kError };

  explicit CandumpReader(std::istream& is, CandumpParseOptions options = {})
      : is_(is), options_(options) {}
  /// kRecord: out holds the next record. kError: error describes the bad line, out untouched.
  Result next(CandumpRecord& out, CandumpError& error);
  [[nodiscard]] std::size_t line_number() const noexcept { return line_no_; }
  /// The comment lines read so far, without their '#' and the blanks after it (the first 64).
  [[nodiscard]] const std::vector<std::string>& comments() const noexcept { return comments_; }
  /// The file ended in a partial line (no newline): the log was cut.
  [[nodiscard]] bool truncated() const noexcept { return truncated_; }
  /// Where and how it was cut (status kCutShort); meaningful when truncated().
  [[nodiscard]] const CandumpError& truncation() const noexcept { return truncation_; }

 private:
  enum class LineRead : std::uint8_t { kLine, kTooLong, kPartial, kEof };
  LineRead read_line();

  std::istream& is_;
  CandumpParseOptions options_;
  std::size_t line_no_ = 0;
  std::string line_;
  std::vector<std::string> comments_;
  bool truncated_ = false;
  CandumpError truncation_{};
};

}  // namespace windhover::tools
