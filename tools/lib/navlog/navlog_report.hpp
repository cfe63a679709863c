// What windhover-navlog prints: with --json one object (the flight's summary, the onboard EKF's
// per-tick horizon NEES and position RMS, the IMU biases, the shadows' numbers), which
// tools/scripts/campaign/nav_consistency.py gathers over seeds (docs/estimator.md, "On the
// plant's sensors"); otherwise one line.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <cstdio>

#include "tools/lib/navlog/navlog_flight.hpp"

namespace windhover::tools::navlog {

/// The --json object of a flight flown with settings.
nlohmann::json to_json(const Scenario& scenario, const Settings& settings, const Run& run);

/// to_json on one line of out (json), or the one-line summary.
void print_report(std::FILE* out, bool json, const Scenario& scenario, const Settings& settings, const Run& run);

}  // namespace windhover::tools::navlog
