#include "tools/lib/canproc/process_summary.hpp"

#include <nlohmann/json.hpp>

#include <utility>

#include "tools/lib/runner/failsafe_summary.hpp"
#include "tools/lib/runner/summary.hpp"

namespace windhover::tools {

nlohmann::json port_json(const hal::socketcan::PortStats& s) {
  return {{"frames_sent", s.frames_sent},
          {"frames_received", s.frames_received},
          {"own_frames_seen", s.own_frames_seen},
          {"send_queue_full", s.send_queue_full},
          {"send_errors", s.send_errors},
          {"send_refused_bus_off", s.send_refused_bus_off},
          {"error_frames", s.error_frames},
          {"bus_off_events", s.bus_off_events},
          {"bus_off", s.bus_off},
          {"restarts", s.restarts},
          {"controller_problems", s.controller_problems},
          {"protocol_errors", s.protocol_errors},
          {"other_errors", s.other_errors},
          {"kernel_drops", s.kernel_drops},
          {"malformed", s.malformed},
          {"receive_errors", s.receive_errors}};
}

nlohmann::json lateness_json(const LatenessStats& st) {
  return {{"ticks", st.ticks()},
          {"late_ticks", st.late_ticks()},
          {"late_threshold_us", st.threshold_us()},
          {"worst_lateness_us", st.worst_us()},
          {"median_lateness_us", st.quantile_us(0.5)},
          {"p99_lateness_us", st.quantile_us(0.99)}};
}

nlohmann::json esc_json(const PlantFlight& f, const char* clock) {
  const auto omega = f.plant.rotor_speeds();
  return {{"clock", clock},
          {"timeout_us", sitl::kEscTimeout_us},
          {"timeouts", f.node.escs().timeouts()},
          {"timed_out_at_end", f.node.escs().timed_out()},
          {"last_command_us", f.last_applied_command_us},
          {"motors_stopped_us", f.motors_stopped ? f.motors_stopped_us : 0},
          {"stop_after_last_command_us", f.motors_stopped ? f.stop_after_last_command_us : 0},
          {"stopped_at_tick", f.motors_stopped ? f.stopped_at_tick : 0},
          {"final_rotor_speeds_radps", {omega[0], omega[1], omega[2], omega[3]}}};
}

nlohmann::json heartbeat_json(const BusWatch& w) {
  return {{"node_status_frames", w.node_status},
          {"last_uptime_s", w.last_uptime_s},
          {"last_health", w.last_health},
          {"node_id", w.last_node}};
}

nlohmann::json direction_json(const FaultRelay& relay, sitl::LinkDirection dir) {
  const RelayDirectionStats& st = relay.stats(dir);
  return {{"received", st.received},
          {"relayed", st.relayed},
          {"pending", relay.pending(dir)},
          {"send_failures", st.send_failures},
          {"error_frames", st.error_frames},
          {"unfaulted", st.unfaulted},
          {"tick_done", st.tick_done},
          {"fault_counters", faults_json(st.faults)}};
}

void print_fc_summary(std::FILE* out, const FcSummary& s) {
  const ProcessFlags& proc = *s.proc;
  nlohmann::json j;
  j["program"] = s.program;
  j["iface"] = proc.iface;
  j["mode"] = proc.mode;
  if (s.lateness != nullptr) {
    j["realtime"] = lateness_json(*s.lateness);
    j["realtime"]["overruns"] = s.overruns;
    j["realtime"]["phase_us"] = s.phase_us;
  } else {
    j["lockstep"] = {{"truth_grace_expired", s.truth_grace_expired}, {"truth_only_steps", s.truth_only_steps}};
  }
  j["exit"] = s.exit;
  j["steps"] = s.steps;
  j["flight"] = flight_counters_json(s.flight);
  j["failsafe"] = failsafe_json(*s.failsafe, s.guard);
  if (!s.faults->empty()) {
    j["faults"] = fault_specs_json(*s.faults);
    j["fault_counters"] = faults_json(s.fault_counters);
  }
  j["port"] = port_json(s.port);
  j["queue_overflows"] = s.queue_overflows;
  if (s.log_lines) j["log_lines"] = *s.log_lines;

  if (proc.json) {
    std::fprintf(out, "%s\n", j.dump().c_str());
  } else {
    std::fprintf(out, "%s: %s mode on %s, %llu control steps, exit: %s\n", s.program,
                 proc.mode.c_str(), proc.iface.c_str(), static_cast<unsigned long long>(s.steps), s.exit);
    std::fprintf(out, "  snapshots %llu, missed %llu, rejected frames %llu; bus errors %llu, bus-off %llu\n",
                 static_cast<unsigned long long>(s.flight.snapshots),
                 static_cast<unsigned long long>(s.flight.missed_snapshots),
                 static_cast<unsigned long long>(s.flight.rejected_frames),
                 static_cast<unsigned long long>(s.port.error_frames),
                 static_cast<unsigned long long>(s.port.bus_off_events));
    if (s.lateness != nullptr) {
      std::fprintf(out, "  late ticks %llu (> %llu us), worst lateness %llu us, overruns %llu\n",
                   static_cast<unsigned long long>(s.lateness->late_ticks()),
                   static_cast<unsigned long long>(s.late_us),
                   static_cast<unsigned long long>(s.lateness->worst_us()),
                   static_cast<unsigned long long>(s.overruns));
    }
  }
}

void print_plant_summary(std::FILE* out, const PlantSummary& s) {
  const ProcessFlags& proc = *s.proc;
  nlohmann::json j = scenario_json(*s.scenario);
  j["program"] = s.program;
  j["iface"] = proc.iface;
  j["mode"] = proc.mode;
  if (s.realtime != nullptr) {
    const PlantRealtimeStats& st = *s.realtime;
    j["realtime"] = {{"publish", lateness_json(st.publish)},
                     {"command_window", lateness_json(st.window)},
                     {"window_us", s.window_us},
                     {"stale_ticks", st.stale_ticks},
                     {"preflight_publishes", st.preflight_publishes}};
  } else {
    const PlantLockstepStats& st = *s.lockstep;
    j["lockstep"] = {{"command_timeouts", st.command_timeouts},
                     {"step_timeout_ms", s.step_timeout_ms},
                     {"ticks_without_command", st.ticks_without_command},
                     {"preflight_publishes", st.preflight_publishes},
                     {"final_answers", st.final_answers},
                     {"fc_returns", st.fc_returns},
                     {"tick_done_frames", s.tick_done_frames}};
  }
  j.update(metrics_json(s.metrics));
  j["outcome"] = s.outcome;
  j["ticks"] = s.ticks;
  j["wall_s"] = s.wall_s;
  const sitl::PlantNodeCounters& pc = s.node;
  j["counters"] = {{"snapshots_sent", pc.snapshots_sent},
                   {"sensor_clipped_fields", pc.clipped_fields},
                   {"esc_commands", pc.commands},
                   {"bad_commands", pc.bad_commands},
                   {"stale_commands", pc.stale_commands},
                   {"foreign_frames", pc.foreign_frames},
                   {"send_failures", pc.send_failures},
                   {"queue_overflows", s.queue_overflows}};
  j["ground"] = ground_json(s.ground);
  j["esc"] = esc_json(*s.flight, s.realtime != nullptr ? "monotonic" : "simulated");
  j["fc_heartbeat"] = heartbeat_json(*s.watch);
  j["port"] = port_json(s.port);
  if (s.fault_counters != nullptr) j["fault_counters"] = faults_json(*s.fault_counters);
  if (s.log_lines) j["log_lines"] = *s.log_lines;

  if (proc.json) {
    std::fprintf(out, "%s\n", j.dump().c_str());
  } else {
    print_metrics_table(out, s.program, *s.scenario, s.metrics);
    std::fprintf(out, "  %s mode on %s: %s in %.2f s wall; %llu commands applied, ESC timeouts %llu, "
                 "bus errors %llu\n",
                 proc.mode.c_str(), proc.iface.c_str(), s.outcome, s.wall_s,
                 static_cast<unsigned long long>(pc.commands),
                 static_cast<unsigned long long>(s.esc_timeouts),
                 static_cast<unsigned long long>(s.port.error_frames));
    if (s.realtime != nullptr) {
      std::fprintf(out, "  late ticks %llu (> %llu us), worst lateness %llu us, stale commands %llu\n",
                   static_cast<unsigned long long>(s.realtime->publish.late_ticks()),
                   static_cast<unsigned long long>(s.late_us),
                   static_cast<unsigned long long>(s.realtime->publish.worst_us()),
                   static_cast<unsigned long long>(s.realtime->stale_ticks));
    } else {
      std::fprintf(out, "  command timeouts %llu (%.0f ms each)\n",
                   static_cast<unsigned long long>(s.lockstep->command_timeouts), s.step_timeout_ms);
    }
  }
}

void print_faultproxy_summary(std::FILE* out, const FaultProxySummary& s) {
  using sitl::LinkDirection;
  const FaultRelay& relay = *s.relay;
  const auto& to_fc = relay.stats(LinkDirection::kToFlightController);
  const auto& to_plant = relay.stats(LinkDirection::kToPlant);
  const double flight_time_s = static_cast<double>(relay.flight_time_us()) / 1e6;
  if (s.json) {
    nlohmann::json j;
    j["program"] = s.program;
    j["fc_iface"] = s.fc_iface;
    j["plant_iface"] = s.plant_iface;
    j["mode"] = s.mode;
    j["seed"] = s.seed;
    j["faults"] = fault_specs_json(*s.faults);
    j["exit"] = s.exit;
    j["flight_time_s"] = flight_time_s;
    j["to_flight_controller"] = direction_json(relay, LinkDirection::kToFlightController);
    j["to_plant"] = direction_json(relay, LinkDirection::kToPlant);
    j["fault_counters"] = faults_json(s.fault_counters);
    j["ports"] = {{"fc", port_json(s.fc_port)}, {"plant", port_json(s.plant_port)}};
    std::fprintf(out, "%s\n", j.dump().c_str());
    return;
  }
  std::fprintf(out, "%s: %s <-> %s, %s mode, exit: %s, flight time %.2f s\n", s.program, s.fc_iface.c_str(),
               s.plant_iface.c_str(), s.mode.c_str(), s.exit, flight_time_s);
  for (const auto& [name, st] : {std::pair{"to the fc   ", &to_fc}, std::pair{"to the plant", &to_plant}}) {
    std::fprintf(out, "  %s: received %llu, relayed %llu, dropped %llu, delayed %llu, duplicated %llu, "
                 "reordered %llu, bit flips %llu, frozen %llu, biased %llu\n",
                 name, static_cast<unsigned long long>(st->received),
                 static_cast<unsigned long long>(st->relayed),
                 static_cast<unsigned long long>(st->faults.dropped),
                 static_cast<unsigned long long>(st->faults.delayed),
                 static_cast<unsigned long long>(st->faults.duplicated),
                 static_cast<unsigned long long>(st->faults.reordered),
                 static_cast<unsigned long long>(st->faults.bitflips),
                 static_cast<unsigned long long>(st->faults.frozen),
                 static_cast<unsigned long long>(st->faults.biased));
  }
}

}  // namespace windhover::tools
