#include "tools/lib/runner/failsafe_summary.hpp"

#include <nlohmann/json.hpp>

#include <string>

#include "firmware/app/flight_telemetry.hpp"
#include "firmware/control/period.hpp"

namespace windhover::tools {

nlohmann::json flight_counters_json(const windhover::app::FlightCounters& c) {
  return {{"snapshots", c.snapshots},           {"missed_snapshots", c.missed_snapshots},
          {"rejected_frames", c.rejected_frames}, {"foreign_frames", c.foreign_frames},
          {"tilt_singular", c.tilt_singular},   {"roll_guarded", c.roll_guarded},
          {"pitch_guarded", c.pitch_guarded},   {"saturated_rotors", c.saturated_rotors},
          {"clipped_commands", c.clipped_commands}, {"send_failures", c.send_failures},
          {"status_frames", c.status_frames},   {"learning_behind", c.learning_behind},
          {"learning_dropped", c.learning_dropped}};
}

nlohmann::json failsafe_json(const safety::Failsafe& fs, const safety::GuardCounters& g) {
  nlohmann::json transitions = nlohmann::json::array();
  for (std::size_t i = 0; i < fs.logged(); ++i) {
    const safety::Transition& t = fs.transition(i);
    transitions.push_back({{"t_s", static_cast<double>(t.tick) * control::kTs_s},
                           {"from", std::string(safety::name(t.from))},
                           {"to", std::string(safety::name(t.to))},
                           {"reason", std::string(safety::name(t.reason))}});
  }
  nlohmann::json j;
  j["engaged"] = fs.engaged();
  j["engaged_at_s"] = fs.engaged() ? nlohmann::json(static_cast<double>(fs.transition(0).tick) * control::kTs_s)
                                   : nlohmann::json(nullptr);
  j["reason"] = fs.engaged() ? std::string(safety::name(fs.transition(0).reason)) : std::string("none");
  j["level"] = std::string(safety::name(fs.level()));
  j["transitions"] = transitions;
  j["transition_count"] = fs.transitions();
  j["ticks"] = {{"fresh", g.fresh_ticks},
                {"late", g.late_ticks},
                {"predicted", g.predicted_ticks},
                {"frozen_snapshots", g.frozen_snapshots},
                {"non_finite_outputs", g.non_finite_outputs}};
  return j;
}

nlohmann::json faults_json(const sitl::FaultCounters& c) {
  return {{"frames", c.frames},         {"dropped", c.dropped},
          {"delayed", c.delayed},    {"duplicated", c.duplicated}, {"reordered", c.reordered},
          {"bitflips", c.bitflips},  {"frozen", c.frozen},         {"biased", c.biased}};
}

nlohmann::json fault_specs_json(const std::vector<sitl::FaultSpec>& specs) {
  nlohmann::json j = nlohmann::json::array();
  for (const sitl::FaultSpec& f : specs) j.push_back(sitl::to_string(f));
  return j;
}

}  // namespace windhover::tools
