// The flight summary every flying program prints: a table for people, one JSON object with
// --json. Keys are part of the interface (README, issue tracker): keep them.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <cstdio>

#include "tools/lib/runner/failsafe_summary.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"

namespace windhover::tools {

/// The true plant's airframe and, under vs_firmware, each value over the firmware's belief.
nlohmann::json plant_json(const Scenario& scenario);
/// trajectory, payload, wind, estimator, esc, seed, duration_s, plant.
nlohmann::json scenario_json(const Scenario& scenario);
/// samples, mse_x .. mse_t, max_x .. max_t (the paper's names).
nlohmann::json metrics_json(const Metrics& metrics);
/// The neural estimators' counters (samples, drops, online steps, protection events).
nlohmann::json estimators_json(const estimation::BankCounters& counters);
nlohmann::json baseline_json(const estimation::BaselineCounters& counters);
/// scenario_json + metrics_json + "counters" (flight task, plant, bus) + "estimators" (neuro).
/// The onboard EKF's errors against the truth and its counters (real sensors only).
nlohmann::json nav_json(const NavMetrics& nav);
nlohmann::json run_json(const Scenario& scenario, const RunResult& result);

/// The human-readable table (title line, MSE and MAX rows).
void print_metrics_table(std::FILE* out, const char* program, const Scenario& scenario,
                         const Metrics& metrics);

}  // namespace windhover::tools
