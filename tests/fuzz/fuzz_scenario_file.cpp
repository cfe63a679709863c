// libFuzzer target: the scenario-file parser (tools/lib/scenario/scenario_file.hpp, TOML through
// toml++; docs/scenario-format.md).
//
// The input is the file's text. Properties: the only exception is ScenarioFileError, and its
// message names the file and a line ("fuzz.toml:LINE:COL: KEY: ..."); an accepted file gives
// a scenario with a finite duration in range, finite vehicles, and a flight configuration
// the firmware side builds.
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "tests/fuzz/fuzz_check.hpp"
#include "tools/lib/scenario/scenario_file.hpp"

namespace wt = windhover::tools;

namespace {

bool names_file_and_line(const std::string& msg) {
  const std::string_view prefix = "fuzz.toml:";
  if (msg.rfind(prefix, 0) != 0) return false;
  return msg.size() > prefix.size() &&
         std::isdigit(static_cast<unsigned char>(msg[prefix.size()])) != 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  wt::ScenarioFile file;
  try {
    file = wt::parse_scenario_text(text, "fuzz.toml");
  } catch (const wt::ScenarioFileError& e) {
    // WINDHOVER_FUZZ_VERBOSE=1 prints why an input was refused (to check a seed file).
    if (std::getenv("WINDHOVER_FUZZ_VERBOSE") != nullptr) std::fprintf(stderr, "%s\n", e.what());
    if (!names_file_and_line(e.what())) {
      std::fprintf(stderr, "error without file and line: %s\n", e.what());
      FUZZ_CHECK(false);
    }
    return 0;
  }
  const wt::Scenario& sc = file.scenario;
  FUZZ_CHECK(std::isfinite(sc.duration_s) && sc.duration_s > 0.0 && sc.duration_s <= 3600.0);
  FUZZ_CHECK(std::isfinite(sc.vehicle.mass_kg) && sc.vehicle.mass_kg > 0.0);
  FUZZ_CHECK(std::isfinite(sc.plant.mass_kg) && sc.plant.mass_kg > 0.0);
  const windhover::app::FlightConfig cfg = wt::flight_config(sc);
  (void)cfg;
  (void)wt::last_tick(sc);
  return 0;
}
