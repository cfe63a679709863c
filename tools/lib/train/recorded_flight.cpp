#include "tools/lib/train/recorded_flight.hpp"
#include "tools/lib/io/input_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <string_view>

namespace windhover::tools {

namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(line.substr(start));
      return out;
    }
    out.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

bool to_double(std::string_view s, double& v) {
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, v);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(v);
}

bool to_int(std::string_view s, long& v) {
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, v);
  return r.ec == std::errc() && r.ptr == end;
}

// The RawCommand field is int14 (firmware/can/esc_scaling.hpp).
constexpr long kEscMin = -8192;
constexpr long kEscMax = 8191;

enum Col : std::size_t {
  kT, kVx, kVy, kVz, kRoll, kPitch,                           // the true state at t_k
  kEsc1, kEsc2, kEsc3, kEsc4, kMassEst, kDistXEst, kDistYEst,  // the controller at tick k
  kCols
};
constexpr const char* kColNames[kCols] = {
    "t_s",  "vx_mps", "vy_mps", "vz_mps",      "roll_rad",        "pitch_rad",      "esc1",
    "esc2", "esc3",   "esc4",   "mass_est_kg", "dist_x_est_mps2", "dist_y_est_mps2"};

}  // namespace

bool parse_flight_csv(std::istream& in, const std::string& source, RecordedFlight& out,
                      std::string& error) {
  std::string line;
  if (!std::getline(in, line)) {
    error = source + ": empty file, expected the CSV header of windhover-sim --csv";
    return false;
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string_view> header = split(line);
  std::array<std::size_t, kCols> idx{};
  for (std::size_t c = 0; c < kCols; ++c) {
    std::size_t found = header.size();
    for (std::size_t h = 0; h < header.size(); ++h) {
      if (header[h] == kColNames[c]) found = h;
    }
    if (found == header.size()) {
      error = source + ":1: column " + kColNames[c] + " missing from the header";
      return false;
    }
    idx[c] = found;
  }

  RecordedFlight f;
  f.source = source;
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = source + ":" + std::to_string(line_no) + ": ";
    if (line.empty()) {
      // A trailing newline is fine; an empty line inside the data is not.
      if (in.peek() == std::char_traits<char>::eof()) break;
      error = where + "empty line";
      return false;
    }
    const std::vector<std::string_view> fields = split(line);
    if (fields.size() != header.size()) {
      if (in.eof()) {
        // The last line, short of fields and without its newline: the writer stopped mid-line
        // (killed). Every line before it is whole; this one is not read.
        f.cut = true;
        f.cut_line = line_no;
        break;
      }
      error = where + std::to_string(fields.size()) + " fields, the header has " +
              std::to_string(header.size());
      return false;
    }
    FlightRow r;
    double* const state_dst[6] = {&r.t_s, &r.vel_mps[0], &r.vel_mps[1], &r.vel_mps[2],
                                  &r.roll_rad, &r.pitch_rad};
    for (std::size_t c = kT; c <= kPitch; ++c) {
      if (!to_double(fields[idx[c]], *state_dst[c])) {
        error = where + kColNames[c] + " \"" + std::string(fields[idx[c]]) +
                "\" is not a finite number";
        return false;
      }
    }
    // The controller columns are all filled (a control step ran) or all empty (last sample).
    std::size_t empty = 0;
    for (std::size_t c = kEsc1; c < kCols; ++c) empty += fields[idx[c]].empty() ? 1u : 0u;
    if (empty != 0 && empty != kCols - kEsc1) {
      error = where + "the controller columns (esc1..esc4, *_est_*) are partly empty";
      return false;
    }
    r.commanded = empty == 0;
    if (r.commanded) {
      for (std::size_t i = 0; i < 4; ++i) {
        const std::size_t c = kEsc1 + i;
        long v = 0;
        if (!to_int(fields[idx[c]], v) || v < kEscMin || v > kEscMax) {
          error = where + kColNames[c] + " \"" + std::string(fields[idx[c]]) +
                  "\" is not a RawCommand value (an integer in [-8192, 8191])";
          return false;
        }
        r.esc_cmd[i] = static_cast<std::int16_t>(v);
      }
      double* const est_dst[3] = {&r.mass_est_kg, &r.dist_x_est_mps2, &r.dist_y_est_mps2};
      for (std::size_t c = kMassEst; c < kCols; ++c) {
        if (!to_double(fields[idx[c]], *est_dst[c - kMassEst])) {
          error = where + kColNames[c] + " \"" + std::string(fields[idx[c]]) +
                  "\" is not a finite number";
          return false;
        }
      }
    }
    if (!f.rows.empty() && !(r.t_s > f.rows.back().t_s)) {
      error = where + "t_s does not increase";
      return false;
    }
    f.rows.push_back(r);
  }
  if (in.bad()) {
    error = source + ": read error";
    return false;
  }
  if (f.rows.size() < 2) {
    error = source + ": " + std::to_string(f.rows.size()) +
            " data rows; a flight needs at least two (one control period)";
    return false;
  }
  out = std::move(f);
  return true;
}

bool read_flight_csv(const std::string& path, RecordedFlight& out, std::string& error) {
  if (!check_input_file(path, InputKind::kFlightCsv, error)) return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  return parse_flight_csv(in, path, out, error);
}

}  // namespace windhover::tools
