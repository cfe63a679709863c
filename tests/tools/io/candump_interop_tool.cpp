// Helper for check_python_can.py: writes a candump log with the project's writer, or reads one
// with the project's reader, and prints each frame as plain fields
//   timestamp_us id extended remote error len HEXDATA
// so an independent client (python-can) can be compared against the structs, not the text.
//   candump_interop_tool write LOG EXPECTED   |   candump_interop_tool read LOG
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "firmware/can/codec.hpp"
#include "tools/lib/io/candump_log.hpp"

using namespace windhover;

namespace {

void print_fields(std::ostream& os, std::uint64_t t, const hal::CanFrame& f) {
  os << t << ' ' << f.id << ' ' << f.extended << ' ' << f.remote << ' ' << f.error << ' '
     << int{f.len} << ' ';
  static const char* hex = "0123456789ABCDEF";
  if (!f.remote) {
    for (std::uint8_t i = 0; i < f.len; ++i) os << hex[f.data[i] >> 4] << hex[f.data[i] & 15];
  }
  os << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "write" && argc == 4) {
    std::ofstream log(argv[2]);
    std::ofstream expected(argv[3]);
    tools::CandumpWriter w(log);
    std::uint64_t t = 1702400000123456u;
    const auto emit = [&](const hal::CanFrame& f) {
      t += 997;
      if (!w.write(t, "vcan0", f)) std::exit(2);
      print_fields(expected, t, f);
    };
    can::SensorSample s;
    s.pos_m = {1.5, -2.25, 20.0};
    s.att_rad = {0.1, -0.2, 3.0};
    s.tick = 42;
    std::array<hal::CanFrame, can::kSensorFrameCount> frames{};
    can::encode_sensor_frames(s, can::AliveCounter(3), frames);
    for (const auto& f : frames) emit(f);
    const std::array<std::int16_t, 4> cmd{1000, 2000, 3000, 4000};
    hal::CanFrame rc;
    can::dronecan::encode_raw_command(cmd, 8, 10, 0, rc);
    emit(rc);
    hal::CanFrame empty;
    empty.id = 0x7FF;
    emit(empty);
    hal::CanFrame rtr;
    rtr.id = 0x123;
    rtr.remote = true;
    rtr.len = 4;
    emit(rtr);
    hal::CanFrame ext;
    ext.extended = true;
    ext.id = 0x1FFFFFFF;
    ext.len = 1;
    ext.data[0] = 0xAB;
    emit(ext);
    hal::CanFrame err;  // CAN_ERR_BUSERROR: the only error class python-can 4.1 recognises
    err.error = true;
    err.id = 0x80;
    err.len = 8;
    emit(err);
    return 0;
  }
  if (mode == "read" && argc == 3) {
    std::ifstream in(argv[2]);
    tools::CandumpReader r(in);
    tools::CandumpRecord rec;
    tools::CandumpError e;
    for (;;) {
      const auto res = r.next(rec, e);
      if (res == tools::CandumpReader::Result::kEof) return 0;
      if (res == tools::CandumpReader::Result::kError) {
        std::cerr << e.to_string() << '\n';
        return 1;
      }
      print_fields(std::cout, rec.timestamp_us, rec.frame);
    }
  }
  std::cerr << "usage: candump_interop_tool write LOG EXPECTED | read LOG\n";
  return 2;
}
