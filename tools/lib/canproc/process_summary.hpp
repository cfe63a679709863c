// The summaries the SocketCAN programs print at the end (windhover-fc, windhover-plant,
// windhover-faultproxy): one JSON object with --json, else a few lines for people; and the
// JSON objects they are made of. The one place of these programs that needs nlohmann/json
// (the mains, drivers and relay need none of it). Keys are part of the interface
// (docs/socketcan.md, docs/faults.md): keep them.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "firmware/app/flight_telemetry.hpp"
#include "firmware/safety/failsafe.hpp"
#include "firmware/safety/tick_guard.hpp"
#include "hal/socketcan/socketcan_port.hpp"
#include "sitl/fault_injector.hpp"
#include "sitl/fault_spec.hpp"
#include "sitl/ground.hpp"
#include "sitl/plant_node.hpp"
#include "tools/lib/canproc/bus_setup.hpp"
#include "tools/lib/canproc/plant_driver.hpp"
#include "tools/lib/canproc/rt_timing.hpp"
#include "tools/lib/faults/relay.hpp"
#include "tools/lib/runner/metrics.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools {

/// The port's counters: frames_sent, frames_received, ..., receive_errors.
nlohmann::json port_json(const hal::socketcan::PortStats& stats);
/// ticks, late_ticks, late_threshold_us, worst_lateness_us, median_lateness_us, p99_lateness_us.
nlohmann::json lateness_json(const LatenessStats& stats);
/// The "esc" object of the plant's summary (clock: "monotonic" or "simulated").
nlohmann::json esc_json(const PlantFlight& flight, const char* clock);
/// The "fc_heartbeat" object of the plant's summary.
nlohmann::json heartbeat_json(const BusWatch& watch);
/// "to_flight_controller" / "to_plant": received, relayed (unfaulted and tick_done frames
/// included / not included), pending, send_failures, error_frames, unfaulted, tick_done,
/// fault_counters {frames, dropped, delayed, duplicated, reordered, bitflips, frozen, biased}.
nlohmann::json direction_json(const FaultRelay& relay, sitl::LinkDirection dir);

/// What windhover-fc reports of its flight.
struct FcSummary {
  const char* program = "";
  const ProcessFlags* proc = nullptr;
  const char* exit = "";
  std::uint64_t steps = 0;
  const LatenessStats* lateness = nullptr;  ///< realtime mode; null in lockstep
  std::uint64_t overruns = 0;               ///< realtime
  std::uint64_t phase_us = 0;               ///< realtime
  std::uint64_t late_us = 0;                ///< realtime
  std::uint64_t truth_grace_expired = 0;    ///< lockstep
  std::uint64_t truth_only_steps = 0;       ///< lockstep
  app::FlightCounters flight{};
  const safety::Failsafe* failsafe = nullptr;
  safety::GuardCounters guard{};
  const std::vector<sitl::FaultSpec>* faults = nullptr;
  sitl::FaultCounters fault_counters{};
  hal::socketcan::PortStats port{};
  std::uint64_t queue_overflows = 0;
  std::optional<std::uint64_t> log_lines{};  ///< with --log
};
void print_fc_summary(std::FILE* out, const FcSummary& s);

/// What windhover-plant reports of its flight.
struct PlantSummary {
  const char* program = "";
  const Scenario* scenario = nullptr;
  const ProcessFlags* proc = nullptr;
  const char* outcome = "";
  std::uint64_t ticks = 0;
  double wall_s = 0.0;
  const PlantRealtimeStats* realtime = nullptr;  ///< realtime mode; null in lockstep
  std::uint64_t window_us = 0;                   ///< realtime
  std::uint64_t late_us = 0;                     ///< realtime
  const PlantLockstepStats* lockstep = nullptr;  ///< lockstep mode; null in realtime
  double step_timeout_ms = 0.0;                  ///< lockstep
  std::uint64_t tick_done_frames = 0;            ///< lockstep, when the run ended (before lingering)
  Metrics metrics{};
  sitl::PlantNodeCounters node{};
  std::uint64_t esc_timeouts = 0;
  std::uint64_t queue_overflows = 0;
  const PlantFlight* flight = nullptr;
  const BusWatch* watch = nullptr;
  hal::socketcan::PortStats port{};
  const sitl::FaultCounters* fault_counters = nullptr;  ///< null without --fault
  std::optional<std::uint64_t> log_lines{};             ///< with --log
  sitl::GroundContact ground{};                         ///< the plant's contact with the ground
};
void print_plant_summary(std::FILE* out, const PlantSummary& s);

/// What windhover-faultproxy reports of its relay.
struct FaultProxySummary {
  const char* program = "";
  std::string fc_iface;
  std::string plant_iface;
  std::string mode;
  std::uint64_t seed = 0;
  bool json = false;
  const std::vector<sitl::FaultSpec>* faults = nullptr;
  const char* exit = "";
  const FaultRelay* relay = nullptr;
  sitl::FaultCounters fault_counters{};
  hal::socketcan::PortStats fc_port{};
  hal::socketcan::PortStats plant_port{};
};
void print_faultproxy_summary(std::FILE* out, const FaultProxySummary& s);

}  // namespace windhover::tools
