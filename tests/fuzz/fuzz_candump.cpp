// libFuzzer target: the candump log reader (tools/lib/io/candump_log.hpp), line parser and file
// reader, against its writer.
//
// The input is a log file. Properties: the reader ends (every next() consumes a line); an
// error names a line and a status; every record it returns is one the writer accepts (reader
// and writer agree on interface names and frames), and the written line parses back to the
// same record; every single line parses to the same result in strict and in lenient mode
// except for the non-log lines lenient mode skips.
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include "tests/fuzz/fuzz_check.hpp"
#include "tools/lib/io/candump_log.hpp"

namespace wt = windhover::tools;

namespace {

bool same_record(const wt::CandumpRecord& a, const wt::CandumpRecord& b) {
  if (a.timestamp_us != b.timestamp_us || a.iface != b.iface || a.fd != b.fd) return false;
  if (a.frame.id != b.frame.id || a.frame.extended != b.frame.extended) return false;
  if (a.fd) {
    if (a.fd_flags != b.fd_flags || a.fd_len != b.fd_len) return false;
    for (std::size_t i = 0; i < a.fd_len; ++i) {
      if (a.fd_data[i] != b.fd_data[i]) return false;
    }
    return true;
  }
  return a.frame == b.frame && a.len8_dlc == b.len8_dlc;
}

void check_round_trip(const wt::CandumpRecord& rec) {
  FUZZ_CHECK(wt::candump_iface_name_ok(rec.iface));
  FUZZ_CHECK(rec.fd || rec.frame.len <= 8);
  FUZZ_CHECK(!rec.fd || rec.fd_len <= wt::kCandumpMaxFdLen);
  const std::optional<std::string> line = wt::format_candump_line(rec);
  FUZZ_CHECK(line.has_value());
  wt::CandumpRecord back;
  const wt::CandumpParseResult r = wt::parse_candump_line(*line, back);
  FUZZ_CHECK(r.ok());
  FUZZ_CHECK(same_record(rec, back));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);

  // Each line alone, strict and lenient.
  std::size_t start = 0;
  for (int lines = 0; start <= text.size() && lines < 64; ++lines) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + start, end - start);
    wt::CandumpRecord strict_rec;
    strict_rec.timestamp_us = 12345;
    const wt::CandumpParseResult strict = wt::parse_candump_line(line, strict_rec);
    wt::CandumpRecord lenient_rec;
    const wt::CandumpParseResult lenient =
        wt::parse_candump_line(line, lenient_rec, wt::CandumpParseOptions{true});
    if (strict.ok()) {
      FUZZ_CHECK(strict.reason.empty());
      FUZZ_CHECK(lenient.ok() && same_record(strict_rec, lenient_rec));
      check_round_trip(strict_rec);
    } else {
      FUZZ_CHECK(strict_rec.timestamp_us == 12345);  // out untouched on failure
      FUZZ_CHECK(strict.status == wt::CandumpStatus::kComment || !strict.reason.empty());
      if (strict.status == wt::CandumpStatus::kNotALogLine) {
        FUZZ_CHECK(lenient.status == wt::CandumpStatus::kSkipped);
      } else {
        FUZZ_CHECK(lenient.status == strict.status && lenient.column == strict.column);
      }
    }
    start = end + 1;
  }

  // The whole input as a file.
  std::istringstream is(text);
  wt::CandumpReader reader(is, wt::CandumpParseOptions{(size & 1u) != 0});
  std::size_t calls = 0;
  for (;;) {
    wt::CandumpRecord rec;
    wt::CandumpError err;
    const auto r = reader.next(rec, err);
    ++calls;
    FUZZ_CHECK(calls <= size + 1);  // every call consumes at least one character
    if (r == wt::CandumpReader::Result::kEof) break;
    if (r == wt::CandumpReader::Result::kError) {
      FUZZ_CHECK(err.line == reader.line_number() && err.line >= 1);
      FUZZ_CHECK(err.status != wt::CandumpStatus::kOk && !err.to_string().empty());
      continue;
    }
    check_round_trip(rec);
  }
  FUZZ_CHECK(reader.truncated() == (!text.empty() && text.back() != '\n'));
  return 0;
}
