#include "tools/lib/faults/fault_campaign.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#include "firmware/control/vehicle.hpp"
#include "firmware/safety/failsafe.hpp"
#include "sitl/fault_spec.hpp"
#include "tools/lib/cli/scenario_cli.hpp"
#include "tools/lib/runner/summary.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools {

namespace {

std::string fmt(double v, const char* f = "%.3f") {
  if (!std::isfinite(v)) return "–";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

double mean_mse(const FaultCaseStats& c) { return c.mse_t_sum / static_cast<double>(c.runs); }

std::vector<std::string> split_case(const std::string& fault) {
  std::vector<std::string> specs;
  std::size_t from = 0;
  while (!fault.empty()) {
    const std::size_t plus = fault.find('+', from);
    specs.push_back(fault.substr(from, plus - from));
    if (plus == std::string::npos) break;
    from = plus + 1;
  }
  return specs;
}

double fault_start_s(const Scenario& sc) {
  double start = 0.0;
  for (const sitl::FaultSpec& s : sc.faults) start = std::max(start, s.start_s);
  return start;
}

void add_nav(FaultCaseStats& cs, const Scenario& sc, const RunResult& r) {
  if (!r.nav.enabled) return;
  cs.nav = true;
  cs.flags_seen |= r.nav.health_flags_seen;
  cs.nav_pos_max_m = std::max(cs.nav_pos_max_m, r.nav.pos_max_m);
  cs.nav_att_max_deg = std::max(cs.nav_att_max_deg, r.nav.att_max_deg);
  if (r.ground.touched) {
    ++cs.touched;
    cs.touchdown_max_mps = std::max(cs.touchdown_max_mps, r.ground.impact_speed_mps);
  }
  if (!r.nav.flagged) return;
  ++cs.flagged;
  const double delay =
      static_cast<double>(r.nav.first_flag_tick) * static_cast<double>(control::kTs_s) - fault_start_s(sc);
  cs.flag_delay_min_s = std::min(cs.flag_delay_min_s, delay);
  cs.flag_delay_max_s = std::max(cs.flag_delay_max_s, delay);
}

void add_flight(FaultCaseStats& cs, const Scenario& sc, const RunResult& r) {
  add_nav(cs, sc, r);
  ++cs.runs;
  cs.mse_t_sum += r.metrics.mse_t;
  cs.max_t_max = std::max(cs.max_t_max, r.metrics.max_t);
  cs.out_of_range += r.audit.out_of_range;
  cs.non_finite += r.audit.non_finite_outputs;
  cs.commands += r.audit.commands;
  cs.predicted += r.guard.predicted_ticks + r.guard.late_ticks;
  cs.ticks += r.ticks;
  if (!r.failsafe.engaged()) return;
  ++cs.engaged;
  const double delay = static_cast<double>(r.failsafe.transition(0).tick) * control::kTs_s - fault_start_s(sc);
  cs.engage_delay_min_s = std::min(cs.engage_delay_min_s, delay);
  cs.engage_delay_max_s = std::max(cs.engage_delay_max_s, delay);
  const std::string reason(safety::name(r.failsafe.transition(0).reason));
  if (cs.reasons.find(reason) == std::string::npos) cs.reasons += (cs.reasons.empty() ? "" : " ") + reason;
  if (r.failsafe.level() == safety::Level::kMotorStop) ++cs.motor_stops;
}

}  // namespace

std::string nav_flag_names(std::uint32_t flags) {
  static constexpr std::array<const char*, 9> kNames{"not_init",  "not_aligned", "pos_timeout",
                                                     "rej_gnss",  "rej_mocap",   "rej_baro",
                                                     "rej_mag",   "cov_blowup",  "numerical"};
  std::string out;
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if ((flags & (1u << i)) != 0) out += (out.empty() ? "" : " ") + std::string(kNames[i]);
  }
  return out;
}

double fault_engage_bound_s() {
  const safety::FailsafeLimits limits{};
  return static_cast<double>(limits.sensor_timeout_ticks + 1) * control::kTs_s;
}

std::uint64_t run_fault_campaign(const FaultCampaignConfig& cfg,
                                 const std::function<void(const FaultTrajectoryResult&)>& on_trajectory) {
  ScenarioFlags base;
  base.estimator = cfg.estimator;
  base.payload = cfg.payload;
  base.duration_s = cfg.duration_s;
  base.sensors = cfg.sensors;
  std::vector<std::string> all = {""};
  all.insert(all.end(), cfg.faults.begin(), cfg.faults.end());
  std::uint64_t bad = 0;
  for (const std::string& traj : cfg.trajectories) {
    base.trajectory = traj;
    FaultTrajectoryResult t{traj, {}};
    for (const std::string& fault : all) {
      FaultCaseStats cs;
      cs.fault = fault;
      for (unsigned seed = 1; seed <= cfg.seeds; ++seed) {
        ScenarioFlags f = base;
        f.seed = seed;
        f.faults = split_case(fault);
        const Scenario sc = to_scenario(f);
        add_flight(cs, sc, run_scenario(sc));
      }
      bad += cs.out_of_range + cs.non_finite;
      t.cases.push_back(cs);
    }
    on_trajectory(t);
  }
  return bad;
}

void print_fault_campaign_header(std::FILE* out, const FaultCampaignConfig& cfg) {
  if (cfg.sensors != "ideal") {
    std::fprintf(out,
                 "Fault campaign: estimator %s, payload %s, sensors %s (the onboard EKF), %.0f s, seeds "
                 "1..%u; the failsafe holds when the EKF loses its position source (no position fused for "
                 "2 s, or 10 consecutive samples gated) and is blind when it is unfit (docs/failsafe.md).\n",
                 cfg.estimator.c_str(), cfg.payload.c_str(), cfg.sensors.c_str(), cfg.duration_s, cfg.seeds);
    return;
  }
  std::fprintf(out,
               "Fault campaign: estimator %s, payload %s, %.0f s, seeds 1..%u; failsafe engagement "
               "bound %.2f s after the fault's start (sensor timeout + one tick).\n",
               cfg.estimator.c_str(), cfg.payload.c_str(), cfg.duration_s, cfg.seeds, fault_engage_bound_s());
}

void print_fault_trajectory_table(std::FILE* out, const FaultTrajectoryResult& t) {
  const double base_mse = mean_mse(t.cases[0]);
  const double base_max = t.cases[0].max_t_max;
  std::fprintf(out, "\n#### %s\n\n", t.trajectory.c_str());
  const bool nav = t.cases[0].nav;
  std::fprintf(out,
               "| fault | MSE_T mean | × fault-free | MAX_T max | × fault-free | predicted ticks | "
               "failsafe engaged | engaged after start [s] | reason | motors stopped | "
               "bad commands |%s\n",
               nav ? " EKF flagged | flagged after start [s] | flags | EKF max pos err [m] | "
                     "EKF max att err [°] | touchdown max [m/s] |"
                   : "");
  std::fprintf(out, "|---|---:|---:|---:|---:|---:|---:|---|---|---:|---:|%s\n",
               nav ? "---:|---|---|---:|---:|---:|" : "");
  for (const FaultCaseStats& c : t.cases) {
    const double mse = mean_mse(c);
    const std::string engaged_after =
        c.engaged ? fmt(c.engage_delay_min_s, "%.2f") + "–" + fmt(c.engage_delay_max_s, "%.2f") : "–";
    std::fprintf(out, "| %s | %s | %s | %s | %s | %s %% | %zu/%zu | %s | %s | %zu/%zu | %llu |",
                 c.fault.empty() ? "none" : c.fault.c_str(), fmt(mse).c_str(), fmt(mse / base_mse, "%.2f").c_str(),
                 fmt(c.max_t_max).c_str(), fmt(c.max_t_max / base_max, "%.2f").c_str(),
                 fmt(100.0 * static_cast<double>(c.predicted) / static_cast<double>(c.ticks), "%.1f").c_str(),
                 c.engaged, c.runs, engaged_after.c_str(), c.reasons.empty() ? "–" : c.reasons.c_str(),
                 c.motor_stops, c.runs, static_cast<unsigned long long>(c.out_of_range + c.non_finite));
    if (nav) {
      const std::string flagged_after =
          c.flagged ? fmt(c.flag_delay_min_s, "%.2f") + "–" + fmt(c.flag_delay_max_s, "%.2f") : "–";
      const std::string names = nav_flag_names(c.flags_seen);
      std::fprintf(out, " %zu/%zu | %s | %s | %s | %s | %s |", c.flagged, c.runs, flagged_after.c_str(),
                   names.empty() ? "–" : names.c_str(), fmt(c.nav_pos_max_m, "%.2f").c_str(),
                   fmt(c.nav_att_max_deg, "%.1f").c_str(),
                   c.touched ? (fmt(c.touchdown_max_mps, "%.1f") + " (" + std::to_string(c.touched) + ")").c_str()
                             : "–");
    }
    std::fputc('\n', out);
  }
  std::fflush(out);
}

void print_fault_campaign_footer(std::FILE* out, std::uint64_t bad_commands) {
  std::fprintf(out, "\nNon-finite or out-of-range commands over all flights: %llu.\n",
               static_cast<unsigned long long>(bad_commands));
}

nlohmann::json fault_trajectory_json(const FaultTrajectoryResult& t) {
  const double base_mse = mean_mse(t.cases[0]);
  const double base_max = t.cases[0].max_t_max;
  nlohmann::json tj;
  tj["trajectory"] = t.trajectory;
  tj["cases"] = nlohmann::json::array();
  for (const FaultCaseStats& c : t.cases) {
    const double mse = mean_mse(c);
    const auto when = [&](double v) { return c.engaged ? nlohmann::json(v) : nlohmann::json(nullptr); };
    tj["cases"].push_back({{"fault", c.fault.empty() ? "none" : c.fault},
                           {"runs", c.runs},
                           {"mse_t_mean", mse},
                           {"max_t_max", c.max_t_max},
                           {"mse_t_ratio", mse / base_mse},
                           {"max_t_ratio", c.max_t_max / base_max},
                           {"predicted_fraction", static_cast<double>(c.predicted) / static_cast<double>(c.ticks)},
                           {"engaged", c.engaged},
                           {"engage_delay_min_s", when(c.engage_delay_min_s)},
                           {"engage_delay_max_s", when(c.engage_delay_max_s)},
                           {"reasons", c.reasons},
                           {"motor_stops", c.motor_stops},
                           {"commands", c.commands},
                           {"out_of_range_commands", c.out_of_range},
                           {"non_finite_outputs", c.non_finite}});
    if (c.nav) {
      nlohmann::json& j = tj["cases"].back();
      const auto flag_when = [&](double v) { return c.flagged ? nlohmann::json(v) : nlohmann::json(nullptr); };
      j["nav"] = {{"flagged", c.flagged},
                  {"flag_delay_min_s", flag_when(c.flag_delay_min_s)},
                  {"flag_delay_max_s", flag_when(c.flag_delay_max_s)},
                  {"flags_seen", nav_flag_names(c.flags_seen)},
                  {"pos_max_m", c.nav_pos_max_m},
                  {"att_max_deg", c.nav_att_max_deg},
                  {"touched_ground", c.touched},
                  {"touchdown_max_mps", c.touchdown_max_mps}};
    }
  }
  return tj;
}

nlohmann::json fault_campaign_json(const FaultCampaignConfig& cfg, const nlohmann::json& trajectories,
                                   std::uint64_t bad_commands) {
  nlohmann::json out;
  out["program"] = "windhover-faults";
  out["estimator"] = cfg.estimator;
  out["payload"] = cfg.payload;
  out["duration_s"] = cfg.duration_s;
  out["sensors"] = cfg.sensors;
  out["seeds"] = cfg.seeds;
  out["engage_bound_s"] = fault_engage_bound_s();
  out["trajectories"] = trajectories;
  out["bad_commands_total"] = bad_commands;
  return out;
}

std::uint64_t print_fault_campaign(std::FILE* out, const FaultCampaignConfig& cfg, bool json) {
  nlohmann::json trajectories = nlohmann::json::array();
  if (!json) print_fault_campaign_header(out, cfg);
  const std::uint64_t bad = run_fault_campaign(cfg, [&](const FaultTrajectoryResult& t) {
    if (json) {
      trajectories.push_back(fault_trajectory_json(t));
    } else {
      print_fault_trajectory_table(out, t);
    }
  });
  if (json) {
    std::fprintf(out, "%s\n", fault_campaign_json(cfg, trajectories, bad).dump().c_str());
  } else {
    print_fault_campaign_footer(out, bad);
  }
  return bad;
}

}  // namespace windhover::tools
