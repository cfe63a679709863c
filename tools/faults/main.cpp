// windhover-faults: the fault campaign. Flies trajectories x faults x seeds in lockstep (the
// in-memory bus with its seeded fault layer) and reports per fault case the tracking error
// against the fault-free flight, whether and when the failsafe engaged (against the fault's
// start and the documented engagement time), and whether anything non-finite or out of range
// left the firmware. docs/faults.md shows its output.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "firmware/trajectory/trajectory.hpp"
#include "sitl/fault_spec.hpp"
#include "tools/runner/scenario.hpp"
#include "tools/cli/scenario_cli.hpp"
#include "tools/faults/options.hpp"
#include "tools/runner/summary.hpp"

namespace wt = windhover::tools;
namespace ws = windhover::sitl;

namespace {

constexpr const char* kProgram = "windhover-faults";

struct CaseStats {
  std::string fault;  // "" = fault-free
  std::size_t runs = 0;
  double mse_t_sum = 0.0;
  double max_t_max = 0.0;
  std::size_t engaged = 0;
  double engage_delay_min = std::numeric_limits<double>::infinity();
  double engage_delay_max = -std::numeric_limits<double>::infinity();
  std::size_t motor_stops = 0;
  std::string reasons;
  std::uint64_t out_of_range = 0;
  std::uint64_t non_finite = 0;
  std::uint64_t commands = 0;
  std::uint64_t predicted = 0;
  std::uint64_t ticks = 0;
};

std::string fmt(double v, const char* f = "%.3f") {
  if (!std::isfinite(v)) return "–";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  wt::FaultsOptions o;
  if (const wt::CliParse p = wt::parse_faults_options(argc, argv, o); !p.run) return wt::finish(p);
  const std::vector<std::string>& trajectories = o.trajectories;
  const std::vector<std::string>& faults = o.faults;
  const unsigned seeds = o.seeds;
  const std::string& estimator = o.estimator;
  const std::string& payload = o.payload;
  const double duration_s = o.duration_s;
  const bool json = o.json;

  wt::ScenarioFlags base_flags;
  base_flags.estimator = estimator;
  base_flags.payload = payload;
  base_flags.duration_s = duration_s;
  const windhover::safety::FailsafeLimits limits{};
  const double engage_bound_s = static_cast<double>(limits.sensor_timeout_ticks + 1) * windhover::control::kTs_s;

  nlohmann::json out;
  out["program"] = kProgram;
  out["estimator"] = estimator;
  out["payload"] = payload;
  out["duration_s"] = duration_s;
  out["seeds"] = seeds;
  out["engage_bound_s"] = engage_bound_s;
  out["trajectories"] = nlohmann::json::array();
  std::uint64_t total_bad = 0;
  if (!json) {
    std::printf("Fault campaign: estimator %s, payload %s, %.0f s, seeds 1..%u; failsafe engagement "
                "bound %.2f s after the fault's start (sensor timeout + one tick).\n",
                estimator.c_str(), payload.c_str(), duration_s, seeds, engage_bound_s);
  }
  for (const std::string& traj : trajectories) {
    base_flags.trajectory = traj;
    std::vector<CaseStats> cases;
    std::vector<std::string> all = {""};
    all.insert(all.end(), faults.begin(), faults.end());
    for (const std::string& fault : all) {
      CaseStats cs;
      cs.fault = fault;
      for (unsigned seed = 1; seed <= seeds; ++seed) {
        wt::ScenarioFlags f = base_flags;
        f.seed = seed;
        std::size_t from = 0;
        while (!fault.empty()) {
          const std::size_t plus = fault.find('+', from);
          f.faults.push_back(fault.substr(from, plus - from));
          if (plus == std::string::npos) break;
          from = plus + 1;
        }
        const wt::Scenario sc = wt::to_scenario(f);
        const wt::RunResult r = wt::run_scenario(sc);
        ++cs.runs;
        cs.mse_t_sum += r.metrics.mse_t;
        cs.max_t_max = std::max(cs.max_t_max, r.metrics.max_t);
        cs.out_of_range += r.audit.out_of_range;
        cs.non_finite += r.audit.non_finite_outputs;
        cs.commands += r.audit.commands;
        cs.predicted += r.guard.predicted_ticks + r.guard.late_ticks;
        cs.ticks += r.ticks;
        if (r.failsafe.engaged()) {
          ++cs.engaged;
          double start = 0.0;
          for (const ws::FaultSpec& s : sc.faults) start = std::max(start, s.start_s);
          const double delay = static_cast<double>(r.failsafe.transition(0).tick) * windhover::control::kTs_s - start;
          cs.engage_delay_min = std::min(cs.engage_delay_min, delay);
          cs.engage_delay_max = std::max(cs.engage_delay_max, delay);
          const std::string reason(windhover::safety::name(r.failsafe.transition(0).reason));
          if (cs.reasons.find(reason) == std::string::npos) cs.reasons += (cs.reasons.empty() ? "" : " ") + reason;
          if (r.failsafe.level() == windhover::safety::Level::kMotorStop) ++cs.motor_stops;
        }
      }
      total_bad += cs.out_of_range + cs.non_finite;
      cases.push_back(cs);
    }
    const double base_mse = cases[0].mse_t_sum / static_cast<double>(cases[0].runs);
    const double base_max = cases[0].max_t_max;
    nlohmann::json tj;
    tj["trajectory"] = traj;
    tj["cases"] = nlohmann::json::array();
    if (!json) {
      std::printf("\n#### %s\n\n", traj.c_str());
      std::printf("| fault | MSE_T mean | × fault-free | MAX_T max | × fault-free | predicted ticks | "
                  "failsafe engaged | engaged after start [s] | reason | motors stopped | "
                  "bad commands |\n");
      std::printf("|---|---:|---:|---:|---:|---:|---:|---|---|---:|---:|\n");
    }
    for (const CaseStats& c : cases) {
      const double mse = c.mse_t_sum / static_cast<double>(c.runs);
      nlohmann::json cj{{"fault", c.fault.empty() ? "none" : c.fault},
                        {"runs", c.runs},
                        {"mse_t_mean", mse},
                        {"max_t_max", c.max_t_max},
                        {"mse_t_ratio", mse / base_mse},
                        {"max_t_ratio", c.max_t_max / base_max},
                        {"predicted_fraction", static_cast<double>(c.predicted) / static_cast<double>(c.ticks)},
                        {"engaged", c.engaged},
                        {"engage_delay_min_s", c.engaged ? nlohmann::json(c.engage_delay_min) : nlohmann::json(nullptr)},
                        {"engage_delay_max_s", c.engaged ? nlohmann::json(c.engage_delay_max) : nlohmann::json(nullptr)},
                        {"reasons", c.reasons},
                        {"motor_stops", c.motor_stops},
                        {"commands", c.commands},
                        {"out_of_range_commands", c.out_of_range},
                        {"non_finite_outputs", c.non_finite}};
      tj["cases"].push_back(cj);
      if (!json) {
        std::printf("| %s | %s | %s | %s | %s | %s %% | %zu/%zu | %s | %s | %zu/%zu | %llu |\n",
                    c.fault.empty() ? "none" : c.fault.c_str(), fmt(mse).c_str(),
                    fmt(mse / base_mse, "%.2f").c_str(), fmt(c.max_t_max).c_str(),
                    fmt(c.max_t_max / base_max, "%.2f").c_str(),
                    fmt(100.0 * static_cast<double>(c.predicted) / static_cast<double>(c.ticks), "%.1f").c_str(),
                    c.engaged, c.runs,
                    c.engaged ? (fmt(c.engage_delay_min, "%.2f") + "–" + fmt(c.engage_delay_max, "%.2f")).c_str() : "–",
                    c.reasons.empty() ? "–" : c.reasons.c_str(), c.motor_stops, c.runs,
                    static_cast<unsigned long long>(c.out_of_range + c.non_finite));
      }
    }
    out["trajectories"].push_back(tj);
    std::fflush(stdout);
  }
  out["bad_commands_total"] = total_bad;
  if (json) {
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("\nNon-finite or out-of-range commands over all flights: %llu.\n",
                static_cast<unsigned long long>(total_bad));
  }
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "%s: error writing the table to stdout\n", kProgram);
    return 2;
  }
  return 0;
}
