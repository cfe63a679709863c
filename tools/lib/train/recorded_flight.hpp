// A recorded flight: the per-tick CSV that `windhover-sim --csv` writes (tools/lib/io/csv_log),
// reduced to the columns the estimators' training needs.
#pragma once

#include <array>
#include <cstdint>
#include <istream>
#include <string>
#include <vector>

namespace windhover::tools {

/// One CSV row: the true state at t_k and what the controller did at tick k.
struct FlightRow {
  double t_s = 0.0;
  std::array<double, 3> vel_mps{};
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  /// The controller ran at this tick (its columns are filled). The last row of a flight has
  /// none: no control step follows the last sample.
  bool commanded = false;
  std::array<std::int16_t, 4> esc_cmd{};  ///< RawCommand values sent for [t_k, t_k+1]
  double mass_est_kg = 0.0;               ///< the mass estimate the controller used at tick k
  double dist_x_est_mps2 = 0.0;           ///< ... and the wind disturbance estimates
  double dist_y_est_mps2 = 0.0;
};

struct RecordedFlight {
  std::string source;  ///< file name, for messages and provenance
  std::vector<FlightRow> rows;
  /// The file ended in a partial line (no newline: the writer was killed mid-line). The rows
  /// before it are kept; the partial one is not parsed.
  bool cut = false;
  std::size_t cut_line = 0;  ///< its 1-based line number
};

/// Parses a flight CSV. The columns are found by name (t_s, vx_mps, vy_mps, vz_mps, roll_rad,
/// pitch_rad, esc1..esc4, mass_est_kg, dist_x_est_mps2, dist_y_est_mps2), so added columns do no harm. Fails with one line
/// naming the file, line and column of the first problem: a missing column, a row with the
/// wrong number of fields, a field that is not a finite number, an ESC value outside the
/// RawCommand int14 range, controller columns partly empty, time not increasing, fewer than
/// two rows. out is unchanged on failure. A last line without its newline and short of fields
/// is a log cut short by a killed writer (RecordedFlight::cut), not an error; the rows before it
/// are read.
bool parse_flight_csv(std::istream& in, const std::string& source, RecordedFlight& out,
                      std::string& error);

/// Opens path and parses it.
bool read_flight_csv(const std::string& path, RecordedFlight& out, std::string& error);

}  // namespace windhover::tools
