// Scenario files: a versioned TOML description of one flight (vehicle as the firmware believes
// it and as the plant flies it, gains, trajectory, payload, wind, sensor noise, estimator,
// duration, seed) and, for windhover-campaign, the grid to fly it over. The format, every key,
// its unit, default and range: docs/scenario-format.md.
//
// Every mistake is an error naming the file, the line and the key: unknown keys, wrong types,
// out-of-range values, missing required keys and malformed TOML.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools {

/// The format version this build reads (`windhover_scenario = 1`).
inline constexpr std::int64_t kScenarioFormatVersion = 1;

/// "FILE:LINE:COLUMN: KEY: what is wrong".
class ScenarioFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The [campaign] table: what windhover-campaign flies the scenario over.
struct CampaignSpec {
  std::vector<trajectory::Path> trajectories;  ///< empty: the scenario's own trajectory
  std::vector<estimation::Mode> estimators;    ///< empty: the campaign's --estimators
  unsigned seeds = 0;                          ///< 0: the campaign's --seeds
  std::string paper;          ///< the paper's tables to print beside: "payload-step", "wind-step"
  std::string mse_table;      ///< e.g. "Table 3"
  std::string max_table;
};

struct ScenarioFile {
  std::string path;
  std::string name;         ///< defaults to the file's stem
  std::string description;
  Scenario scenario{};
  CampaignSpec campaign{};
};

/// Reads and checks a scenario file; throws ScenarioFileError.
ScenarioFile load_scenario_file(const std::string& path);
/// The same for text in memory; source names the text in errors.
ScenarioFile parse_scenario_text(std::string_view text, const std::string& source);

}  // namespace windhover::tools
