// windhover-navlog's command line (tools/navlog/main.cpp), parsed apart from the flight.
#pragma once

#include <string>

#include "tools/lib/cli/cli_parse.hpp"
#include "tools/lib/navlog/navlog_flight.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools {

struct NavlogOptions {
  Scenario scenario;         ///< its sensors mocap or gnss (checked by the parser)
  navlog::Settings settings; ///< the shadows' flags
  std::string csv_path;      ///< --csv FILE: one row per tick
  bool json = false;         ///< --json
};

/// Parses windhover-navlog's argv into o; nothing is printed, nothing exits, nothing throws.
CliParse parse_navlog_options(int argc, const char* const* argv, NavlogOptions& o);

}  // namespace windhover::tools
