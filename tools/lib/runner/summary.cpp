#include "tools/lib/runner/summary.hpp"

#include <nlohmann/json.hpp>

#include "firmware/control/period.hpp"

#include <string>

namespace windhover::tools {

nlohmann::json plant_json(const Scenario& sc) {
  const sitl::Airframe& p = sc.plant;
  const control::VehicleParams& b = sc.vehicle;
  return {{"mass_kg", p.mass_kg},
          {"ixx_kgm2", p.ixx_kgm2},
          {"iyy_kgm2", p.iyy_kgm2},
          {"izz_kgm2", p.izz_kgm2},
          {"thrust_coeff_Ns2", p.thrust_coeff_Ns2},
          {"drag_coeff_Nms2", p.drag_coeff_Nms2},
          {"arm_m", p.arm_m},
          {"vs_firmware",
           {{"mass", p.mass_kg / b.mass_kg},
            {"inertia", {p.ixx_kgm2 / b.ixx_kgm2, p.iyy_kgm2 / b.iyy_kgm2, p.izz_kgm2 / b.izz_kgm2}},
            {"thrust", p.thrust_coeff_Ns2 / b.thrust_coeff_Ns2},
            {"drag", p.drag_coeff_Nms2 / b.drag_coeff_Nms2},
            {"arm", p.arm_m / b.arm_m}}}};
}

nlohmann::json scenario_json(const Scenario& sc) {
  nlohmann::json j;
  j["trajectory"] = std::string(trajectory::name(sc.trajectory));
  j["payload"] = std::string(sitl::name(sc.payload));
  j["wind"] = std::string(sitl::name(sc.wind));
  j["estimator"] = std::string(estimation::name(sc.estimator));
  j["esc"] = sc.vehicle.reversible_rotors ? "reversible" : "forward-only";
  j["seed"] = sc.seed;
  j["duration_s"] = sc.duration_s;
  j["mass_handover"] = sc.estimator_settings.mass_handover;
  if (sc.estimator == estimation::Mode::kNeuro) {
    j["bootstrap"] = std::string(estimation::name(sc.estimator_settings.bootstrap));
  }
  j["plant"] = plant_json(sc);
  if (!sc.faults.empty()) j["faults"] = fault_specs_json(sc.faults);
  return j;
}

nlohmann::json metrics_json(const Metrics& m) {
  nlohmann::json j;
  j["samples"] = m.samples;
  j["mse_x"] = m.mse_x;
  j["mse_y"] = m.mse_y;
  j["mse_z"] = m.mse_z;
  j["mse_t"] = m.mse_t;
  j["max_x"] = m.max_x;
  j["max_y"] = m.max_y;
  j["max_z"] = m.max_z;
  j["max_t"] = m.max_t;
  return j;
}

std::string untrained_reason(const estimation::EstimatorCounters& c,
                             const estimation::TrainingStatus& t) {
  if (c.offline_trainings > 0 || t.from_weights) return {};
  using estimation::EstimatorPhase;
  switch (t.phase) {
    case EstimatorPhase::kCollect:
      if (t.data_samples < t.min_samples) {
        return "too few samples (" + std::to_string(t.data_samples) + " of " +
               std::to_string(t.min_samples) + ")";
      }
      return "collection not finished (" + std::to_string(t.collected_ticks) + " of " +
             std::to_string(t.collect_ticks) + " ticks)";
    case EstimatorPhase::kAwaitBatch: return "offline training waiting for the shared trainer";
    case EstimatorPhase::kBatch: return "offline training not finished";
    case EstimatorPhase::kOnline: break;
  }
  return "not trained";
}

nlohmann::json estimators_json(const estimation::BankCounters& b) {
  auto one = [](const estimation::EstimatorCounters& c, const estimation::TrainingStatus& t) {
    const std::string why = untrained_reason(c, t);
    nlohmann::json j{{"samples", c.samples},
                          {"dropped_singular", c.singular},
                          {"dropped_implausible", c.implausible},
                          {"dropped_non_finite", c.non_finite_targets},
                          {"offline_trainings", c.offline_trainings},
                          {"online_steps", c.online_steps},
                          {"online_improved", c.online_improved},
                          {"clamped", c.clamped},
                          {"rate_limited", c.rate_limited},
                          {"nominal_ticks", c.nominal_ticks},
                          {"resets_non_finite", c.resets_non_finite},
                          {"resets_divergence", c.resets_divergence},
                          {"resets_mu_limit", c.resets_mu_limit}};
    // Trained: an offline training finished (or the flight started from weights); reason says
    // why not otherwise; ready: the network gave the estimates at the flight's end.
    j["trained"] = why.empty();
    j["reason"] = why.empty() ? nlohmann::json(nullptr) : nlohmann::json(why);
    j["ready"] = t.phase == estimation::EstimatorPhase::kOnline;
    return j;
  };
  return nlohmann::json{{"mass", one(b.mass, b.mass_training)},
                        {"dist_x", one(b.dist_x, b.dist_x_training)},
                        {"dist_y", one(b.dist_y, b.dist_y_training)},
                        {"batch_units", b.batch_units},
                        {"held_ticks", b.held_ticks}};
}

nlohmann::json baseline_json(const estimation::BaselineCounters& b) {
  auto one = [](const estimation::BaselineChannelCounters& c) {
    return nlohmann::json{{"samples", c.samples},
                          {"dropped_singular", c.singular},
                          {"dropped_implausible", c.implausible},
                          {"dropped_non_finite", c.non_finite_targets},
                          {"clamped", c.clamped},
                          {"rate_limited", c.rate_limited},
                          {"projected", c.projected},
                          {"resets_non_finite", c.resets_non_finite}};
  };
  return nlohmann::json{{"mass", one(b.mass)},
                        {"dist_x", one(b.dist_x)},
                        {"dist_y", one(b.dist_y)},
                        {"held_ticks", b.held_ticks}};
}

nlohmann::json nav_json(const NavMetrics& n) {
  nlohmann::json sensors = nlohmann::json::object();
  static constexpr const char* kNames[4] = {"gnss", "mocap", "baro", "mag"};  // nav::Sensor
  for (std::size_t i = 0; i < n.sensors.size(); ++i) {
    const NavMetrics::SensorCounts& c = n.sensors[i];
    if (c.received == 0) continue;
    sensors[kNames[i]] = {{"received", c.received},
                          {"fused", c.fused},
                          {"rejected_gate", c.rejected_gate},
                          {"rejected_late", c.rejected_late},
                          {"rejected_input", c.rejected_input},
                          {"resets", c.resets}};
  }
  return {{"samples", n.samples},
          {"pos_rms_m", n.pos_rms_m},
          {"vel_rms_mps", n.vel_rms_mps},
          {"att_rms_deg", n.att_rms_deg},
          {"pos_max_m", n.pos_max_m},
          {"att_max_deg", n.att_max_deg},
          {"healthy", n.health_flags == 0},
          {"health_flags", n.health_flags},
          {"health_flags_seen", n.health_flags_seen},
          {"first_flag_s", n.flagged ? nlohmann::json(static_cast<double>(n.first_flag_tick) * static_cast<double>(control::kTs_s))
                                     : nlohmann::json(nullptr)},
          {"unhealthy_ticks", n.unhealthy_ticks},
          {"degraded_ticks", n.degraded_ticks},
          {"imu_intervals", n.imu_intervals},
          {"refused_imu", n.refused_imu},
          {"held_imu", n.held_imu},
          {"bad_messages", n.bad_messages},
          {"dropped_samples", n.dropped_samples},
          {"sensors", sensors}};
}

nlohmann::json ground_json(const sitl::GroundContact& g) {
  nlohmann::json j;
  j["contact"] = g.contact;
  j["landed"] = g.landed;
  j["first_contact_s"] = g.touched ? nlohmann::json(g.first_contact_s) : nlohmann::json(nullptr);
  j["impact_speed_mps"] = g.touched ? nlohmann::json(g.impact_speed_mps) : nlohmann::json(nullptr);
  return j;
}

nlohmann::json run_json(const Scenario& sc, const RunResult& r) {
  nlohmann::json j = scenario_json(sc);
  j.update(metrics_json(r.metrics));
  j["counters"] = {
      {"snapshots", r.fc.snapshots},         {"missed_snapshots", r.fc.missed_snapshots},
      {"rejected_frames", r.fc.rejected_frames}, {"tilt_singular", r.fc.tilt_singular},
      {"roll_guarded", r.fc.roll_guarded},   {"pitch_guarded", r.fc.pitch_guarded},
      {"saturated_rotors", r.fc.saturated_rotors}, {"clipped_commands", r.fc.clipped_commands},
      {"mass_handovers", r.fc.mass_handovers},
      {"learning_behind", r.fc.learning_behind}, {"learning_dropped", r.fc.learning_dropped},
      {"sensor_clipped_fields", r.plant.clipped_fields}, {"esc_commands", r.plant.commands},
      {"esc_timeouts", r.esc_timeouts},      {"bus_frames", r.bus_frames},
      {"rx_overflows", r.rx_overflows},      {"stale_commands", r.plant.stale_commands}};
  if (sc.estimator == estimation::Mode::kNeuro) {
    j["estimators"] = estimators_json(r.estimators);
    // The classic estimator that covered the collection (and still runs beside the networks).
    if (sc.estimator_settings.bootstrap != estimation::Bootstrap::kNone) {
      j["estimators"]["bootstrap"] = baseline_json(r.baseline);
    }
  }
  if (sc.estimator == estimation::Mode::kDob || sc.estimator == estimation::Mode::kRls) {
    j["estimators"] = baseline_json(r.baseline);
  }
  j["failsafe"] = failsafe_json(r.failsafe, r.guard);
  j["command_audit"] = {{"commands", r.audit.commands},
                        {"out_of_range", r.audit.out_of_range},
                        {"status_frames", r.audit.status_frames},
                        {"non_finite_outputs", r.audit.non_finite_outputs}};
  if (!sc.faults.empty()) j["fault_counters"] = faults_json(r.faults);
  j["ground"] = ground_json(r.ground);
  if (r.nav.enabled) j["nav"] = nav_json(r.nav);
  return j;
}

void print_estimator_training(std::FILE* out, const Scenario& sc, const RunResult& r) {
  if (sc.estimator != estimation::Mode::kNeuro) return;
  const estimation::BankCounters& b = r.estimators;
  const struct {
    const char* name;
    const estimation::EstimatorCounters& c;
    const estimation::TrainingStatus& t;
  } nets[] = {{"mass", b.mass, b.mass_training},
              {"dist_x", b.dist_x, b.dist_x_training},
              {"dist_y", b.dist_y, b.dist_y_training}};
  std::string line = "  networks:";
  for (const auto& n : nets) {
    const std::string why = untrained_reason(n.c, n.t);
    line += std::string(n.name == nets[0].name ? " " : ", ") + n.name +
            (why.empty() ? " trained" : " never trained: " + why);
  }
  std::fprintf(out, "%s\n", line.c_str());
}

void print_metrics_table(std::FILE* out, const char* program, const Scenario& sc,
                         const Metrics& m) {
  std::fprintf(out, "%s: %s, payload %s, wind %s, estimator %s, %.2f s (%llu samples)\n", program,
               std::string(trajectory::name(sc.trajectory)).c_str(),
               std::string(sitl::name(sc.payload)).c_str(), std::string(sitl::name(sc.wind)).c_str(),
               std::string(estimation::name(sc.estimator)).c_str(), sc.duration_s,
               static_cast<unsigned long long>(m.samples));
  std::fprintf(out, "  %-6s %12s %12s %12s %12s\n", "", "x", "y", "z", "T");
  std::fprintf(out, "  %-6s %12.4f %12.4f %12.4f %12.4f\n", "MSE", m.mse_x, m.mse_y, m.mse_z,
               m.mse_t);
  std::fprintf(out, "  %-6s %12.4f %12.4f %12.4f %12.4f\n", "MAX", m.max_x, m.max_y, m.max_z,
               m.max_t);
  std::fprintf(out, "  (MSE_T is the mean Euclidean error (24); see docs/results.md)\n");
}

void print_run_json(std::FILE* out, const Scenario& scenario, const RunResult& result) {
  std::fprintf(out, "%s\n", run_json(scenario, result).dump().c_str());
}

std::string sim_weights_provenance(const Scenario& scenario, const std::string& started_from) {
  const nlohmann::json j = {{"tool", "windhover-sim"},
                            {"scenario", scenario_json(scenario)},
                            {"started_from", started_from}};
  return j.dump();
}

}  // namespace windhover::tools
