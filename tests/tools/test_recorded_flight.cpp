// The recorded-flight reader: it reads what windhover-sim --csv writes, value for value, and
// refuses every malformed file with the file, line and cause.
#include "tools/lib/train/recorded_flight.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "tests/tools/temp_path.hpp"
#include "tools/lib/io/csv_log.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"

namespace windhover::tools {
namespace {

// Records the ticks a CsvLog sees, to compare the parsed rows against.
class Tee final : public RunObserver {
 public:
  explicit Tee(CsvLog& log) : log_(log) {}
  void on_tick(const TickRecord& r) override {
    log_.on_tick(r);
    FlightRow row;
    row.t_s = r.t_s;
    row.vel_mps = r.state.vel_mps;
    row.roll_rad = r.state.att_rad[0];
    row.pitch_rad = r.state.att_rad[1];
    row.commanded = r.fc != nullptr;
    if (r.fc != nullptr) {
      row.esc_cmd = r.fc->esc_cmd;
      row.mass_est_kg = r.fc->estimates.mass_kg;
      row.dist_x_est_mps2 = r.fc->estimates.dist_x_mps2;
      row.dist_y_est_mps2 = r.fc->estimates.dist_y_mps2;
    }
    rows.push_back(row);
  }
  std::vector<FlightRow> rows;

 private:
  CsvLog& log_;
};

TEST(RecordedFlight, ReadsWhatWindhoverSimWrites) {
  Scenario sc;
  sc.estimator = estimation::Mode::kNeuro;
  sc.duration_s = 0.5;
  const auto path = test::temp_path("flight.csv");
  CsvLog log(path.string());
  ASSERT_TRUE(log.ok());
  Tee rec(log);
  run_scenario(sc, &rec);
  ASSERT_TRUE(log.close());

  RecordedFlight f;
  std::string error;
  ASSERT_TRUE(read_flight_csv(path.string(), f, error)) << error;
  std::filesystem::remove(path);
  ASSERT_EQ(f.rows.size(), rec.rows.size());
  ASSERT_EQ(f.rows.size(), 51u);
  for (std::size_t k = 0; k < f.rows.size(); ++k) {
    SCOPED_TRACE(k);
    const FlightRow& a = f.rows[k];
    const FlightRow& b = rec.rows[k];
    EXPECT_NEAR(a.t_s, b.t_s, 1e-9);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(a.vel_mps[i], b.vel_mps[i], 1e-8 * (1.0 + std::abs(b.vel_mps[i])));
    EXPECT_NEAR(a.roll_rad, b.roll_rad, 1e-9);
    EXPECT_NEAR(a.pitch_rad, b.pitch_rad, 1e-9);
    EXPECT_EQ(a.commanded, b.commanded);
    EXPECT_EQ(a.esc_cmd, b.esc_cmd);
    EXPECT_NEAR(a.mass_est_kg, b.mass_est_kg, 1e-9);
    EXPECT_NEAR(a.dist_x_est_mps2, b.dist_x_est_mps2, 1e-9);
    EXPECT_NEAR(a.dist_y_est_mps2, b.dist_y_est_mps2, 1e-9);
  }
  EXPECT_FALSE(f.rows.back().commanded);  // the last sample has no control step
}

std::string header() { return CsvLog::header(); }

// A line with every one of the 40 columns of CsvLog::header(): t, state, reference, controller.
std::string row(const std::string& t, const std::string& esc1 = "100",
                const std::string& mass_est = "0.52", const std::string& vx = "0") {
  std::ostringstream s;
  s << t << "," << "0,0,20," << vx << ",0,0," << "0,0,0,0,0,0," << "1,0,20,"
    << "0,0,0,0,0," << "1,0,0,0," << "0,0,0,0," << esc1 << ",100,100,100," << "0.52," << mass_est
    << ",0,0,0,0,0";
  return s.str();
}
std::string last_row(const std::string& t) {
  return t + ",0,0,20,0,0,0,0,0,0,0,0,0,1,0,20,,,,,,,,,,,,,,,,,,0.52,,0,,0,,0";
}

bool parse(const std::string& text, std::string& error) {
  std::istringstream in(text);
  RecordedFlight f;
  f.source = "untouched";
  const bool ok = parse_flight_csv(in, "f.csv", f, error);
  if (!ok) {
    EXPECT_EQ(f.source, "untouched");  // nothing changed on failure
  }
  return ok;
}

TEST(RecordedFlight, TheTestRowsMatchTheLoggersColumns) {
  std::string error;
  EXPECT_TRUE(parse(header() + "\n" + row("0.00") + "\n" + last_row("0.01") + "\n", error)) << error;
}

TEST(RecordedFlight, MalformedFilesAreRefusedWithLineAndCause) {
  std::string no_mass_est = header();
  no_mass_est.replace(no_mass_est.find("mass_est_kg"), 11, "mass_guess");
  const std::string h = header() + "\n";
  const struct {
    const char* name;
    std::string text;
    const char* message;
  } cases[] = {
      {"empty", "", "f.csv: empty file"},
      {"header_only", h, "f.csv: 0 data rows"},
      {"one_row", h + row("0.00") + "\n", "f.csv: 1 data rows"},
      {"column_missing", no_mass_est + "\n" + row("0.00") + "\n", "f.csv:1: column mass_est_kg missing"},
      {"not_csv", "hello world\n1 2 3\n", "f.csv:1: column t_s missing"},
      {"short_row", h + row("0.00") + "\n0.01,1,2\n", "f.csv:3: 3 fields, the header has 40"},
      {"long_row", h + row("0.00") + ",7\n" + last_row("0.01"), "f.csv:2: 41 fields, the header has 40"},
      {"not_a_number", h + row("0.00", "100", "0.52", "fast") + "\n" + last_row("0.01"), "f.csv:2: vx_mps \"fast\" is not a finite number"},
      {"nan", h + row("0.00", "100", "nan") + "\n" + last_row("0.01"), "f.csv:2: mass_est_kg \"nan\" is not a finite number"},
      {"inf_time", h + row("inf") + "\n" + last_row("0.01"), "f.csv:2: t_s \"inf\" is not a finite number"},
      {"esc_range", h + row("0.00", "9000") + "\n" + last_row("0.01"), "f.csv:2: esc1 \"9000\" is not a RawCommand value"},
      {"esc_fraction", h + row("0.00", "12.5") + "\n" + last_row("0.01"), "f.csv:2: esc1 \"12.5\" is not a RawCommand value"},
      {"partly_empty", h + row("0.00", "") + "\n" + last_row("0.01"), "f.csv:2: the controller columns (esc1..esc4, *_est_*) are partly empty"},
      {"time_backwards", h + row("0.01") + "\n" + last_row("0.00"), "f.csv:3: t_s does not increase"},
      {"blank_line", h + row("0.00") + "\n\n" + last_row("0.01"), "f.csv:3: empty line"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    std::string error;
    EXPECT_FALSE(parse(c.text, error));
    EXPECT_NE(error.find(c.message), std::string::npos) << "error was: " << error;
  }
}

TEST(RecordedFlight, WindowsLineEndsAndATrailingNewlineAreAccepted) {
  std::string error;
  EXPECT_TRUE(parse(header() + "\r\n" + row("0.00") + "\r\n" + last_row("0.01") + "\r\n", error)) << error;
  EXPECT_TRUE(parse(header() + "\n" + row("0.00") + "\n" + last_row("0.01"), error)) << error;
}

TEST(RecordedFlight, MissingFileIsRefused) {
  RecordedFlight f;
  std::string error;
  EXPECT_FALSE(read_flight_csv("/nonexistent/flight.csv", f, error));
  EXPECT_EQ(error, "/nonexistent/flight.csv: cannot open: No such file or directory");
}

}  // namespace
}  // namespace windhover::tools
