// The failsafe's and the injected faults' part of a flight summary, for every program that
// flies the firmware (windhover-sim, the campaign, windhover-fc, which does not link the plant).
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "firmware/safety/failsafe.hpp"
#include "firmware/safety/tick_guard.hpp"
#include "sitl/fault_injector.hpp"

namespace windhover::app {
struct FlightCounters;
}

namespace windhover::tools {

/// "failsafe": {"engaged", "engaged_at_s" (null if never), "reason" (of the first transition,
/// "none" if never), "level" (at the end), "transitions": [{"t_s", "from", "to", "reason"}],
/// "transition_count", "ticks": {"fresh", "late", "predicted", "frozen_snapshots",
/// "non_finite_outputs"}}.
/// The flight task's counters (windhover-fc --json "flight").
nlohmann::json flight_counters_json(const app::FlightCounters& c);

nlohmann::json failsafe_json(const safety::Failsafe& failsafe, const safety::GuardCounters& ticks);
/// What the injected faults did ("fault_counters": {"frames", "dropped", ...}); the specs are
/// in scenario_json's "faults" (fault_specs_json).
nlohmann::json faults_json(const sitl::FaultCounters& counters);
/// The specs as given (e.g. "drop:0.1@0-15"), one string each.
nlohmann::json fault_specs_json(const std::vector<sitl::FaultSpec>& specs);

}  // namespace windhover::tools
