// windhover-campaign's command line (tools/campaign/main.cpp), parsed apart from the campaign
// so that the parser can be tested and fuzzed on its own (tests/fuzz/fuzz_tool_cli.cpp).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "sitl/airframe.hpp"
#include "tools/lib/cli/cli_parse.hpp"

namespace windhover::tools {

struct CampaignOptions {
  std::vector<std::string> files;
  std::vector<std::string> experiments;
  std::string payload;
  std::string wind;
  std::vector<std::string> estimators;  ///< default: every estimator
  unsigned seeds = 10;
  double duration_s = 15.0;
  std::string esc = "reversible";
  std::string mass_handover;
  std::string bootstrap;
  bool json = false;
  bool all_seeds = false;
  unsigned jobs = 1;  ///< default: the machine's cores
  std::string out_dir;
  std::string shard_text;
  std::vector<std::string> merge_dirs;
  bool stats = false;
  sitl::AirframeScale plant_scale;
  // Which flags were given (the files' [campaign] grid and defaults apply to the others).
  bool given_experiments = false;
  bool given_payload_or_wind = false;
  bool given_grid = false;  ///< --estimators or --seeds
  bool given_duration = false;
  bool given_esc = false;
  bool given_mass_handover = false;
  bool given_bootstrap = false;
  std::string sensors = "ideal";
  bool given_sensors = false;
  bool given_plant_scale = false;
};

/// Parses windhover-campaign's argv into o; nothing is printed, nothing exits, nothing throws.
/// Refuses scenario files with --experiments/--payload/--wind and --experiments with
/// --payload/--wind (exit 2).
CliParse parse_campaign_options(int argc, const char* const* argv, CampaignOptions& o);

}  // namespace windhover::tools
