// libFuzzer target: windhover-train's reader of recorded flights (tools/lib/train/recorded_flight.hpp,
// the CSV of windhover-sim --csv).
//
// The input is the file. Properties: no exception escapes; a refused file leaves the output as
// it was and names the source; an accepted one has at least two rows, time strictly
// increasing, finite values and int14 ESC commands.
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

#include "tests/fuzz/fuzz_check.hpp"
#include "tools/lib/train/recorded_flight.hpp"

namespace wt = windhover::tools;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  wt::RecordedFlight flight;
  flight.source = "untouched";
  std::string error;
  if (!wt::parse_flight_csv(in, "fuzz.csv", flight, error)) {
    FUZZ_CHECK(flight.source == "untouched" && flight.rows.empty());
    FUZZ_CHECK(error.rfind("fuzz.csv", 0) == 0);
    return 0;
  }
  FUZZ_CHECK(flight.rows.size() >= 2);
  for (std::size_t i = 0; i < flight.rows.size(); ++i) {
    const wt::FlightRow& r = flight.rows[i];
    FUZZ_CHECK(std::isfinite(r.t_s) && std::isfinite(r.roll_rad) && std::isfinite(r.pitch_rad));
    for (double v : r.vel_mps) FUZZ_CHECK(std::isfinite(v));
    FUZZ_CHECK(std::isfinite(r.mass_est_kg) && std::isfinite(r.dist_x_est_mps2) &&
               std::isfinite(r.dist_y_est_mps2));
    for (std::int16_t c : r.esc_cmd) FUZZ_CHECK(c >= -8192 && c <= 8191);
    if (i > 0) FUZZ_CHECK(r.t_s > flight.rows[i - 1].t_s);
  }
  return 0;
}
