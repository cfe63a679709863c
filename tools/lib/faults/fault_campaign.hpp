// The fault campaign of windhover-faults: trajectories × faults × seeds flown in lockstep (the
// in-memory bus with its seeded fault layer), each fault case against the fault-free flight:
// tracking error, whether and when the failsafe engaged (against the fault's start and the
// documented engagement time), and whether anything non-finite or out of range left the
// firmware. docs/faults.md shows its output.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace windhover::tools {

struct FaultCampaignConfig {
  std::vector<std::string> trajectories;
  std::vector<std::string> faults;  ///< cases; a case joins several specs with '+'
  unsigned seeds = 5;
  std::string estimator = "nominal";
  std::string payload = "step";
  double duration_s = 15.0;
  std::string sensors = "ideal";  ///< --sensors (sitl/sensors/sensor_params.hpp)
};

/// One fault case over the seeds (fault "" = the fault-free flight every case is compared with).
struct FaultCaseStats {
  std::string fault;
  std::size_t runs = 0;
  double mse_t_sum = 0.0;
  double max_t_max = 0.0;
  std::size_t engaged = 0;
  double engage_delay_min_s = std::numeric_limits<double>::infinity();
  double engage_delay_max_s = -std::numeric_limits<double>::infinity();
  std::size_t motor_stops = 0;
  std::string reasons;  ///< the failsafe's first reasons, space-separated, each once
  std::uint64_t out_of_range = 0;
  std::uint64_t non_finite = 0;
  std::uint64_t commands = 0;
  std::uint64_t predicted = 0;  ///< predicted or late ticks
  std::uint64_t ticks = 0;
  // Real sensors (--sensors mocap, gnss): the onboard EKF's verdict and errors.
  bool nav = false;
  std::size_t flagged = 0;  ///< flights whose EKF raised a health flag
  double flag_delay_min_s = std::numeric_limits<double>::infinity();  ///< first flag after the start
  double flag_delay_max_s = -std::numeric_limits<double>::infinity();
  std::uint32_t flags_seen = 0;  ///< nav::HealthFlag bits raised in any flight
  double nav_pos_max_m = 0.0;    ///< largest EKF position error of any flight
  double nav_att_max_deg = 0.0;
  std::size_t touched = 0;       ///< flights that touched the ground ...
  double touchdown_max_mps = 0.0;  ///< ... the fastest first touchdown
};

/// The EKF's health flag bits as short names, space-separated ("pos_timeout rej_baro").
std::string nav_flag_names(std::uint32_t flags);

struct FaultTrajectoryResult {
  std::string trajectory;
  std::vector<FaultCaseStats> cases;  ///< cases[0] is the fault-free flight
};

/// The failsafe's documented engagement bound after a fault's start [s]: the sensor timeout
/// plus one tick.
double fault_engage_bound_s();

/// Flies the campaign; on_trajectory is called as each trajectory's cases are done (so that a
/// long campaign prints as it goes). Returns the number of bad (non-finite or out-of-range)
/// commands over all flights.
std::uint64_t run_fault_campaign(const FaultCampaignConfig& cfg,
                                 const std::function<void(const FaultTrajectoryResult&)>& on_trajectory);

/// The campaign's header, one trajectory's table and the closing line, in docs/faults.md's layout.
void print_fault_campaign_header(std::FILE* out, const FaultCampaignConfig& cfg);
void print_fault_trajectory_table(std::FILE* out, const FaultTrajectoryResult& t);
void print_fault_campaign_footer(std::FILE* out, std::uint64_t bad_commands);
/// windhover-faults' report: runs the campaign and prints to out the tables as each trajectory
/// is done, or (json) one JSON object at the end. Returns the out-of-range commands.
std::uint64_t print_fault_campaign(std::FILE* out, const FaultCampaignConfig& cfg, bool json);

/// One trajectory's cases as the JSON array element of windhover-faults --json.
nlohmann::json fault_trajectory_json(const FaultTrajectoryResult& t);
/// The whole --json object around the trajectories' elements.
nlohmann::json fault_campaign_json(const FaultCampaignConfig& cfg, const nlohmann::json& trajectories,
                                   std::uint64_t bad_commands);

}  // namespace windhover::tools
