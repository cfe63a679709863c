// The flight summary every flying program prints: a table for people, one JSON object with
// --json. Keys are part of the interface (README, issue tracker): keep them.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <cstdio>
#include <string>

#include "tools/lib/runner/failsafe_summary.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"

namespace windhover::tools {

/// The true plant's airframe and, under vs_firmware, each value over the firmware's belief.
nlohmann::json plant_json(const Scenario& scenario);
/// trajectory, payload, wind, estimator, esc, seed, duration_s, plant.
nlohmann::json scenario_json(const Scenario& scenario);
/// samples, mse_x .. mse_t, max_x .. max_t (the paper's names).
nlohmann::json metrics_json(const Metrics& metrics);
/// Why a neural estimator never trained ("too few samples (12 of 20)", ...); empty when an
/// offline training finished or it started from weights.
std::string untrained_reason(const estimation::EstimatorCounters& counters,
                             const estimation::TrainingStatus& training);
/// The neural estimators' counters (samples, drops, online steps, protection events) and, per
/// network, trained / reason / ready.
nlohmann::json estimators_json(const estimation::BankCounters& counters);
/// Neuro only: one line saying which networks trained, and why not the others.
void print_estimator_training(std::FILE* out, const Scenario& scenario, const RunResult& result);
nlohmann::json baseline_json(const estimation::BaselineCounters& counters);
/// The onboard EKF's errors against the truth and its counters (real sensors only).
nlohmann::json nav_json(const NavMetrics& nav);
/// contact, first_contact_s (null when never touched), impact_speed_mps (null likewise),
/// landed: the plant's contact with the ground at z = 0 (sitl/ground.hpp).
nlohmann::json ground_json(const sitl::GroundContact& ground);
/// scenario_json + metrics_json + "counters" (flight task, plant, bus) + "estimators" (neuro)
/// + "ground".
nlohmann::json run_json(const Scenario& scenario, const RunResult& result);
/// run_json on one line of out (windhover-sim --json).
void print_run_json(std::FILE* out, const Scenario& scenario, const RunResult& result);
/// The provenance of the weights windhover-sim --save-weights writes (EstimatorWeights): the
/// tool, the scenario flown and the weights file it started from (empty: none).
std::string sim_weights_provenance(const Scenario& scenario, const std::string& started_from);

/// The human-readable table (title line, MSE and MAX rows).
void print_metrics_table(std::FILE* out, const char* program, const Scenario& scenario,
                         const Metrics& metrics);

}  // namespace windhover::tools
