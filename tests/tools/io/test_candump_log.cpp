// candump log writer and reader: exact output format, round trips, and every malformed case.
#include "tools/lib/io/candump_log.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

using namespace windhover::tools;
using windhover::hal::CanFrame;

namespace {

CanFrame std_frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  for (const std::uint8_t b : bytes) f.data[f.len++] = b;
  return f;
}

CandumpParseResult parse(std::string_view line, CandumpRecord& rec,
                         CandumpParseOptions opt = {}) {
  return parse_candump_line(line, rec, opt);
}

/// Parses a line that must fail with status at column; checks the record stayed untouched.
void expect_error(std::string_view line, CandumpStatus status, std::size_t column) {
  CandumpRecord rec;
  rec.timestamp_us = 777;
  rec.iface = "untouched";
  rec.frame.id = 0x5A5;
  rec.frame.len = 3;
  const auto r = parse(line, rec);
  EXPECT_EQ(r.status, status) << line << " -> " << to_string(r.status) << ": " << r.reason;
  EXPECT_EQ(r.column, column) << line << ": " << r.reason;
  EXPECT_FALSE(r.reason.empty()) << line;
  EXPECT_EQ(rec.timestamp_us, 777u) << line;
  EXPECT_EQ(rec.iface, "untouched") << line;
  EXPECT_EQ(rec.frame.id, 0x5A5u) << line;
  EXPECT_EQ(rec.frame.len, 3) << line;
}

}  // namespace

TEST(CandumpWriter, MatchesCandumpLogFormat) {
  // candump -l: "(%010ld.%06ld) %*s " then ID#DATA, uppercase, no separators.
  EXPECT_EQ(*format_candump_line(1702400000123456u, "vcan0", std_frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF})),
            "(1702400000.123456) vcan0 123#DEADBEEF");
  EXPECT_EQ(*format_candump_line(0, "can0", std_frame(0x7, {})), "(0000000000.000000) can0 007#");
  EXPECT_EQ(*format_candump_line(12000001, "vcan0", std_frame(0x7FF, {0x0a})),
            "(0000000012.000001) vcan0 7FF#0A");
  // More than 10 digits of seconds are written in full.
  EXPECT_EQ(*format_candump_line(12345678901000000u, "vcan0", std_frame(0x1, {})),
            "(12345678901.000000) vcan0 001#");
}

TEST(CandumpWriter, ExtendedRemoteAndErrorFrames) {
  CanFrame ext = std_frame(0x0804060A, {0xE8, 0x0F, 0x40, 0x7B, 0x82, 0xE8, 0x0F, 0xC0});
  ext.extended = true;
  EXPECT_EQ(*format_candump_frame(ext), "0804060A#E80F407B82E80FC0");
  CanFrame rtr;
  rtr.id = 0x123;
  rtr.remote = true;
  EXPECT_EQ(*format_candump_frame(rtr), "123#R");
  rtr.len = 5;
  rtr.data[0] = 0xFF;  // data of a remote frame is not written
  EXPECT_EQ(*format_candump_frame(rtr), "123#R5");
  CanFrame err = std_frame(0x40, {0, 0, 0, 0, 0, 0, 0, 0});
  err.error = true;  // CAN_ERR_BUSOFF
  EXPECT_EQ(*format_candump_frame(err), "20000040#0000000000000000");
}

TEST(CandumpWriter, RefusesUnwritableFrames) {
  EXPECT_FALSE(format_candump_frame(std_frame(0x800, {})));
  CanFrame ext;
  ext.extended = true;
  ext.id = 0x20000000;
  EXPECT_FALSE(format_candump_frame(ext));
  CanFrame longf;
  longf.len = 9;
  EXPECT_FALSE(format_candump_frame(longf));
  CanFrame err;
  err.error = true;
  err.remote = true;
  EXPECT_FALSE(format_candump_frame(err));
  EXPECT_FALSE(format_candump_line(0, "", std_frame(1, {})));
  EXPECT_FALSE(format_candump_line(0, "vcan 0", std_frame(1, {})));
  EXPECT_FALSE(format_candump_line(0, "a_very_long_interface", std_frame(1, {})));
  std::ostringstream os;
  CandumpWriter w(os);
  EXPECT_FALSE(w.write(0, "vcan0", std_frame(0x800, {})));
  EXPECT_EQ(os.str(), "");
  EXPECT_EQ(w.lines_written(), 0u);
}

TEST(CandumpReader, ParsesTheDocumentedExample) {
  CandumpRecord rec;
  const auto r = parse("(1702400000.123456) vcan0 123#DEADBEEF", rec);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(rec.timestamp_us, 1702400000123456u);
  EXPECT_EQ(rec.iface, "vcan0");
  EXPECT_EQ(rec.frame, std_frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}));
  EXPECT_FALSE(rec.frame.extended);
}

TEST(CandumpReader, AcceptsLowercaseSeparatorsDirectionAndPadding) {
  CandumpRecord rec;
  ASSERT_TRUE(parse("(0000000001.000002) vcan0 1ab#de.ad.be.ef", rec).ok());
  EXPECT_EQ(rec.frame, std_frame(0x1AB, {0xDE, 0xAD, 0xBE, 0xEF}));
  EXPECT_EQ(rec.timestamp_us, 1000002u);
  ASSERT_TRUE(parse("(1.000000) vcan0 123#11 T", rec).ok());
  EXPECT_EQ(rec.frame, std_frame(0x123, {0x11}));
  ASSERT_TRUE(parse("(1.000000) vcan0 123#11 R\r", rec).ok());
  ASSERT_TRUE(parse("(1.000000)   can1  123#.11.22", rec).ok());  // candump pads interfaces
  EXPECT_EQ(rec.iface, "can1");
  EXPECT_EQ(rec.frame, std_frame(0x123, {0x11, 0x22}));
  ASSERT_TRUE(parse("(1.000000) vcan0 123#r", rec).ok());
  EXPECT_TRUE(rec.frame.remote);
}

TEST(CandumpReader, OddCasesRoundTrip) {
  CanFrame empty = std_frame(0x123, {});
  CanFrame eight = std_frame(0x000, {1, 2, 3, 4, 5, 6, 7, 8});
  CanFrame ext = std_frame(0x1FFFFFFF, {0xAB});
  ext.extended = true;
  CanFrame ext_small = std_frame(0x00000123, {});
  ext_small.extended = true;  // 8 digits: extended even when the value would fit 11 bits
  CanFrame rtr0;
  rtr0.id = 0x7FF;
  rtr0.remote = true;
  CanFrame rtr8 = rtr0;
  rtr8.len = 8;
  CanFrame rtr_ext = rtr8;
  rtr_ext.extended = true;
  rtr_ext.id = 0x12345678;
  rtr_ext.len = 3;
  CanFrame err = std_frame(0x40, {0, 0, 0, 0, 0, 0, 0, 0});
  err.error = true;
  CanFrame err_empty;
  err_empty.error = true;
  err_empty.id = 0x1FFFFFFF;
  std::ostringstream os;
  CandumpWriter w(os);
  const CanFrame frames[] = {empty, eight, ext, ext_small, rtr0, rtr8, rtr_ext, err, err_empty};
  std::uint64_t t = 1702400000000000u;
  for (const CanFrame& f : frames) ASSERT_TRUE(w.write(t += 1001, "vcan0", f));
  EXPECT_EQ(w.lines_written(), std::size(frames));

  std::istringstream is(os.str());
  CandumpReader reader(is);
  CandumpRecord rec;
  CandumpError err_out;
  t = 1702400000000000u;
  for (const CanFrame& f : frames) {
    ASSERT_EQ(reader.next(rec, err_out), CandumpReader::Result::kRecord) << err_out.to_string();
    EXPECT_EQ(rec.timestamp_us, t += 1001);
    EXPECT_EQ(rec.iface, "vcan0");
    EXPECT_EQ(rec.frame, f) << *format_candump_frame(f);
    EXPECT_EQ(rec.frame.data, f.data) << "bytes past len are zero on both sides";
  }
  EXPECT_EQ(reader.next(rec, err_out), CandumpReader::Result::kEof);
  // Writing what was read gives the same bytes (deterministic output).
  std::istringstream again(os.str());
  CandumpReader r2(again);
  std::ostringstream os2;
  CandumpWriter w2(os2);
  while (r2.next(rec, err_out) == CandumpReader::Result::kRecord) {
    w2.write(rec.timestamp_us, rec.iface, rec.frame);
  }
  EXPECT_EQ(os2.str(), os.str());
}

TEST(CandumpReader, MalformedLinesGivePreciseErrors) {
  // column is 1-based and points at the offending character.
  expect_error("vcan0 123#00", CandumpStatus::kNotALogLine, 1);
  expect_error("", CandumpStatus::kNotALogLine, 1);
  expect_error("(1702400000) vcan0 123#00", CandumpStatus::kBadTimestamp, 12);
  expect_error("(.123456) vcan0 123#00", CandumpStatus::kBadTimestamp, 2);
  expect_error("(1.12345) vcan0 123#00", CandumpStatus::kBadTimestamp, 9);
  expect_error("(1.1234567) vcan0 123#00", CandumpStatus::kBadTimestamp, 10);
  expect_error("(1.12345x) vcan0 123#00", CandumpStatus::kBadTimestamp, 9);
  expect_error("(1.123456 vcan0 123#00", CandumpStatus::kBadTimestamp, 10);
  expect_error("(99999999999999999999.000000) vcan0 123#00", CandumpStatus::kBadTimestamp, 2);
  expect_error("(1.123456)vcan0 123#00", CandumpStatus::kBadInterface, 11);
  expect_error("(1.123456) ", CandumpStatus::kBadInterface, 12);
  expect_error("(1.123456) abcdefghijklmnop 123#00", CandumpStatus::kBadInterface, 12);
  expect_error("(1.123456) vcan0", CandumpStatus::kMissingFrame, 17);
  expect_error("(1.123456) vcan0 12300", CandumpStatus::kMissingHash, 18);
  expect_error("(1.123456) vcan0 12#00", CandumpStatus::kBadId, 18);
  expect_error("(1.123456) vcan0 12345#00", CandumpStatus::kBadId, 18);
  expect_error("(1.123456) vcan0 1G3#00", CandumpStatus::kBadId, 19);
  expect_error("(1.123456) vcan0 800#00", CandumpStatus::kIdOutOfRange, 18);
  expect_error("(1.123456) vcan0 FFF#00", CandumpStatus::kIdOutOfRange, 18);
  expect_error("(1.123456) vcan0 40000000#00", CandumpStatus::kIdOutOfRange, 18);
  expect_error("(1.123456) vcan0 A0000001#00", CandumpStatus::kIdOutOfRange, 18);
  expect_error("(1.123456) vcan0 123##", CandumpStatus::kBadFd, 23);
  expect_error("(1.123456) vcan0 123##G00", CandumpStatus::kBadFd, 23);
  expect_error("(1.123456) vcan0 20000040##100", CandumpStatus::kBadFd, 27);
  expect_error("(1.123456) vcan0 123##1000102030405060708", CandumpStatus::kBadFd, 41);
  expect_error("(1.123456) vcan0 123##R", CandumpStatus::kBadFd, 23);
  expect_error("(1.123456) vcan0 123#0001020304050607_8", CandumpStatus::kBadDlc, 39);
  expect_error("(1.123456) vcan0 123#00010203040506_9", CandumpStatus::kBadDlc, 36);
  expect_error("(1.123456) vcan0 123#0001020304050607_9x", CandumpStatus::kTrailingGarbage, 40);
  expect_error("(1.123456) vcan0 123#00\x01", CandumpStatus::kBadCharacter, 24);
  expect_error(std::string_view("(1.123456) vcan0 123#00\0", 24), CandumpStatus::kBadCharacter, 24);
  expect_error(std::string_view("\0(1.123456) vcan0 123#00", 24), CandumpStatus::kBadCharacter, 1);
  expect_error("\x89PNG", CandumpStatus::kNotALogLine, 1);
  expect_error(std::string(5000, '('), CandumpStatus::kLineTooLong, 4097);
  expect_error("(1.123456) vcan0 123#R9", CandumpStatus::kBadRemote, 23);
  expect_error("(1.123456) vcan0 123#R12", CandumpStatus::kBadRemote, 24);
  expect_error("(1.123456) vcan0 20000040#R", CandumpStatus::kBadRemote, 27);
  expect_error("(1.123456) vcan0 123#0G", CandumpStatus::kBadHex, 23);
  expect_error("(1.123456) vcan0 123#G0", CandumpStatus::kBadHex, 22);
  expect_error("(1.123456) vcan0 123#001", CandumpStatus::kBadHex, 24);
  expect_error("(1.123456) vcan0 123#00..11", CandumpStatus::kBadHex, 25);
  expect_error("(1.123456) vcan0 123#000102030405060708", CandumpStatus::kTooManyBytes, 38);
  expect_error("(1.123456) vcan0 123#00 X", CandumpStatus::kTrailingGarbage, 25);
  expect_error("(1.123456) vcan0 123#00 T T", CandumpStatus::kTrailingGarbage, 27);
  expect_error("(1.123456) vcan0 123#00 Tx", CandumpStatus::kTrailingGarbage, 25);
}

TEST(CandumpReader, LenientModeSkipsNonLogLinesOnly) {
  CandumpParseOptions lenient;
  lenient.skip_non_log_lines = true;
  CandumpRecord rec;
  EXPECT_EQ(parse("# a comment", rec, lenient).status, CandumpStatus::kComment);
  EXPECT_EQ(parse("# a comment", rec).status, CandumpStatus::kComment);
  EXPECT_EQ(parse("", rec, lenient).status, CandumpStatus::kSkipped);
  EXPECT_EQ(parse("(1.123456) vcan0 800#00", rec, lenient).status, CandumpStatus::kIdOutOfRange);

  std::istringstream is(
      "DROPCOUNT: dropped 1 CAN frame on 'vcan0' socket (total drops 1)\n"
      "(1.000000) vcan0 123#01\n"
      "\n"
      "(2.000000) vcan0 123#zz\n"
      "(3.000000) vcan0 124#02\n");
  CandumpReader reader(is, lenient);
  CandumpError e;
  ASSERT_EQ(reader.next(rec, e), CandumpReader::Result::kRecord);
  EXPECT_EQ(rec.timestamp_us, 1000000u);
  ASSERT_EQ(reader.next(rec, e), CandumpReader::Result::kError);
  EXPECT_EQ(e.line, 4u);
  EXPECT_EQ(e.column, 22u);
  EXPECT_EQ(e.status, CandumpStatus::kBadHex);
  EXPECT_EQ(e.to_string(), "line 4, column 22: bad_hex: non-hex character 'z' in data");
  EXPECT_EQ(rec.timestamp_us, 1000000u) << "record untouched on error";
  ASSERT_EQ(reader.next(rec, e), CandumpReader::Result::kRecord) << "reading continues";
  EXPECT_EQ(rec.frame.id, 0x124u);
  EXPECT_EQ(reader.next(rec, e), CandumpReader::Result::kEof);

  std::istringstream strict_is("# comment\nnot a log line\n(1.000000) vcan0 123#01\n");
  CandumpReader strict(strict_is);
  ASSERT_EQ(strict.next(rec, e), CandumpReader::Result::kError);
  EXPECT_EQ(e.line, 2u);
  EXPECT_EQ(e.status, CandumpStatus::kNotALogLine);
  ASSERT_EQ(strict.comments().size(), 1u);
  EXPECT_EQ(strict.comments()[0], "comment");
}

TEST(CandumpReader, CanFdFramesAnyFlagsNibble) {
  CandumpRecord rec;
  ASSERT_TRUE(parse("(1.000000) vcan1 123##1DEADBEEF", rec).ok());
  EXPECT_TRUE(rec.fd);
  EXPECT_EQ(rec.fd_flags, 1);
  EXPECT_EQ(rec.fd_len, 4);
  EXPECT_EQ(rec.fd_data[0], 0xDE);
  EXPECT_EQ(rec.frame.id, 0x123u);
  EXPECT_FALSE(rec.frame.extended);
  EXPECT_EQ(rec.frame.len, 0) << "FD payload is not in the classic frame";
  ASSERT_TRUE(parse("(1.000000) vcan1 12345678##5", rec).ok());
  EXPECT_TRUE(rec.fd);
  EXPECT_TRUE(rec.frame.extended);
  EXPECT_EQ(rec.fd_flags, 5);
  EXPECT_EQ(rec.fd_len, 0);
  std::string sixty_four = "(1.000000) vcan1 7FF##f";
  for (int i = 0; i < 64; ++i) sixty_four += (i % 2 == 0) ? ".a5" : "5A";
  ASSERT_TRUE(parse(sixty_four, rec).ok()) << parse(sixty_four, rec).reason;
  EXPECT_EQ(rec.fd_len, 64);
  EXPECT_EQ(rec.fd_flags, 0xF);
  EXPECT_EQ(*format_candump_frame(rec), "7FF##F" + [] {
    std::string d;
    for (int i = 0; i < 32; ++i) d += "A55A";
    return d;
  }());
  expect_error(sixty_four + "00", CandumpStatus::kTooManyBytes, sixty_four.size() + 1);
  // Every FD length a DLC gives, written and read back.
  for (const int len : {0, 1, 7, 8, 12, 16, 20, 24, 32, 48, 64}) {
    const auto n = static_cast<std::uint8_t>(len);
    CandumpRecord w;
    w.timestamp_us = 5;
    w.iface = "vcan1";
    w.frame.id = 0x100;
    w.fd = true;
    w.fd_flags = 4;
    w.fd_len = n;
    for (std::uint8_t i = 0; i < n; ++i) w.fd_data[i] = i;
    const auto line = format_candump_line(w);
    ASSERT_TRUE(line) << int(n);
    CandumpRecord back;
    ASSERT_TRUE(parse(*line, back).ok()) << *line;
    EXPECT_EQ(*format_candump_line(back), *line);
    EXPECT_EQ(back.fd_data, w.fd_data);
  }
  CandumpRecord bad;
  bad.iface = "vcan1";
  bad.fd = true;
  bad.fd_len = 9;
  EXPECT_FALSE(format_candump_line(bad)) << "no DLC gives 9 bytes";
}

TEST(CandumpReader, Len8DlcSuffixRoundTrips) {
  CandumpRecord rec;
  ASSERT_TRUE(parse("(1.000000) can0 123#0011223344556677_C", rec).ok());
  EXPECT_EQ(rec.len8_dlc, 0xC);
  EXPECT_EQ(rec.frame.len, 8);
  EXPECT_EQ(*format_candump_line(rec), "(0000000001.000000) can0 123#0011223344556677_C");
}

// Issue 12's finding: the reader took names the writer refused (with '\r', '\0', '\n'), so a
// log read and written again silently lost lines. Now both apply candump_iface_name_ok, and
// \v, \f split fields as sscanf("%s") does in canplayer.
TEST(CandumpReader, ReaderAndWriterAgreeOnInterfaceNames) {
  const std::string lines[] = {
      "(1.000000) vcan0\r 123#00",   "(1.000000) vcan0 123#00\r",   "(1.000000) vc\van0 123#00",
      "(1.000000) vcan0\f123#00",    "(1.000000)\vvcan0\v123#00",  "(1.000000) vc\nan0 123#00",
      std::string("(1.000000) vc\0n0 123#00", 23), "(1.000000) v\x01" "an0 123#00",
      "(1.000000) v\x7F 123#00",     "(1.000000) vcan\xC3\xA9 123#00", "(1.000000) 0123456789abcde 123#00",
      "(1.000000) 0123456789abcdef 123#00"};
  std::size_t accepted = 0;
  for (const std::string& line : lines) {
    CandumpRecord rec;
    const auto r = parse(line, rec);
    if (!r.ok()) {
      EXPECT_NE(r.column, 0u) << r.reason;
      continue;
    }
    ++accepted;
    EXPECT_TRUE(candump_iface_name_ok(rec.iface)) << line;
    const auto out = format_candump_line(rec);
    ASSERT_TRUE(out) << "the writer refuses what the reader accepted: " << line;
    CandumpRecord again;
    ASSERT_TRUE(parse(*out, again).ok()) << *out;
    EXPECT_EQ(again.iface, rec.iface);
    EXPECT_EQ(again.frame, rec.frame);
  }
  EXPECT_EQ(accepted, 6u) << "\r, \f, \v separate fields; UTF-8 and 15 characters are names";
  CandumpRecord rec;
  ASSERT_TRUE(parse("(1.000000)\vvcan0\v123#00", rec).ok());
  EXPECT_EQ(rec.iface, "vcan0");
  for (const char* name : {"vcan0\r", "vc\van0", "vc\fn", "v\n", "a\x01", "v\x7F", "", "0123456789abcdef"}) {
    EXPECT_FALSE(candump_iface_name_ok(name)) << name;
    EXPECT_FALSE(format_candump_line(0, name, std_frame(1, {})));
  }
  EXPECT_FALSE(format_candump_line(0, std::string_view("a\0b", 3), std_frame(1, {})));
}

TEST(CandumpReader, CutLastLineIsReportedAndTheLinesBeforeItRead) {
  // The writer killed in the middle of its third line: "124#DE" would parse, but it is not
  // the frame that was on the bus (its bytes were cut), so it must not be used.
  std::istringstream is("(1.000000) vcan0 123#01\n# note\n(2.000000) vcan0 124#02\n(3.000000) vcan0 125#DE");
  CandumpReader reader(is);
  CandumpRecord rec;
  CandumpError e;
  ASSERT_EQ(reader.next(rec, e), CandumpReader::Result::kRecord);
  ASSERT_EQ(reader.next(rec, e), CandumpReader::Result::kRecord);
  EXPECT_EQ(rec.frame.id, 0x124u);
  EXPECT_FALSE(reader.truncated());
  EXPECT_EQ(reader.next(rec, e), CandumpReader::Result::kEof);
  EXPECT_EQ(rec.frame.id, 0x124u) << "the partial line is not a record";
  ASSERT_TRUE(reader.truncated());
  EXPECT_EQ(reader.truncation().line, 4u);
  EXPECT_EQ(reader.truncation().status, CandumpStatus::kCutShort);
  EXPECT_EQ(reader.truncation().column, 24u);
  EXPECT_NE(reader.truncation().to_string().find("line 4"), std::string::npos);
  EXPECT_EQ(reader.next(rec, e), CandumpReader::Result::kEof) << "stays at the end";

  std::istringstream whole("(1.000000) vcan0 123#01\n");
  CandumpReader ok(whole);
  ASSERT_EQ(ok.next(rec, e), CandumpReader::Result::kRecord);
  EXPECT_EQ(ok.next(rec, e), CandumpReader::Result::kEof);
  EXPECT_FALSE(ok.truncated());
}

TEST(CandumpReader, VeryLongLineIsOneErrorAndReadingGoesOn) {
  std::istringstream is(std::string(100000, 'A') + "\n(1.000000) vcan0 123#01\n");
  CandumpReader reader(is);
  CandumpRecord rec;
  CandumpError e;
  ASSERT_EQ(reader.next(rec, e), CandumpReader::Result::kError);
  EXPECT_EQ(e.line, 1u);
  EXPECT_EQ(e.status, CandumpStatus::kLineTooLong);
  ASSERT_EQ(reader.next(rec, e), CandumpReader::Result::kRecord);
  EXPECT_EQ(reader.line_number(), 2u);
}

TEST(CandumpWriter, CommentsAreOneLineEach) {
  std::ostringstream os;
  CandumpWriter w(os);
  EXPECT_TRUE(w.write_comment("windhover-sim trajectory=linear"));
  EXPECT_FALSE(w.write_comment("two\nlines"));
  EXPECT_EQ(os.str(), "# windhover-sim trajectory=linear\n");
}

// Random lines (seeded; the seed is printed so a failure can be replayed): bytes drawn from the
// characters a log line holds, mutations of valid lines, and arbitrary bytes. Every line is
// either a record that the writer writes back and the reader reads to the same record, or an
// error whose column lies within the line; never a crash (the sanitizer build runs this too).
TEST(CandumpReader, RandomLinesAreRecordsThatRoundTripOrLocatedErrors) {
  const std::uint32_t seed = 20261215;
  std::uint64_t state = seed;
  const auto next = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::uint32_t>(state >> 33);
  };
  const std::string alphabet = "(0123456789.) #RrABCDEFabcdef_vcan\t\v\f\r\n";
  const std::string valid[] = {"(1702400000.123456) vcan0 123#DEADBEEF", "(0000000001.000000) vcan1 12345678##511223344",
                               "(0000000001.000000) can0 7FF#R8", "(0000000001.000000) vcan0 20000040#0000000000000000"};
  std::size_t records = 0;
  for (int n = 0; n < 200000; ++n) {
    std::string line;
    switch (next() % 3) {
      case 0: {
        const std::size_t len = next() % 60;
        for (std::size_t i = 0; i < len; ++i) line += alphabet[next() % alphabet.size()];
        break;
      }
      case 1: {
        line = valid[next() % std::size(valid)];
        const int edits = 1 + static_cast<int>(next() % 3);
        for (int e = 0; e < edits && !line.empty(); ++e) {
          const std::size_t at = next() % line.size();
          switch (next() % 3) {
            case 0: line[at] = alphabet[next() % alphabet.size()]; break;
            case 1: line.erase(at, 1); break;
            default: line.insert(at, 1, alphabet[next() % alphabet.size()]); break;
          }
        }
        break;
      }
      default: {
        const std::size_t len = next() % 40;
        for (std::size_t i = 0; i < len; ++i) line += static_cast<char>(next() & 0xFF);
        break;
      }
    }
    CandumpRecord rec;
    const auto r = parse_candump_line(line, rec);
    if (r.status == CandumpStatus::kComment) continue;
    if (!r.ok()) {
      ASSERT_GE(r.column, 1u) << "seed " << seed << " line " << n;
      ASSERT_LE(r.column, line.size() + 1) << "seed " << seed << " line " << n;
      ASSERT_FALSE(r.reason.empty());
      continue;
    }
    ++records;
    const auto out = format_candump_line(rec);
    ASSERT_TRUE(out) << "seed " << seed << " line " << n << ": the writer refuses what the reader read";
    CandumpRecord back;
    ASSERT_TRUE(parse_candump_line(*out, back).ok()) << *out;
    ASSERT_EQ(*format_candump_line(back), *out);
    ASSERT_EQ(back.iface, rec.iface);
  }
  EXPECT_GT(records, 1000u) << "the generator reaches valid lines too";
}
