// windhover-campaign: flies every trajectory with each estimator for one disturbance and
// prints the paper-style table (ours beside the paper's value where the paper has one).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "tools/common/paper_tables.hpp"
#include "tools/common/scenario.hpp"

namespace wt = windhover::tools;
using windhover::trajectory::Kind;

namespace {

constexpr std::array<const char*, 8> kKeys = {"mse_x", "mse_y", "mse_z", "mse_t",
                                              "max_x", "max_y", "max_z", "max_t"};

std::array<double, 8> cells(const wt::Metrics& m) {
  return {m.mse_x, m.mse_y, m.mse_z, m.mse_t, m.max_x, m.max_y, m.max_z, m.max_t};
}

// The paper's value for a cell, where it publishes one for this configuration.
std::optional<double> paper_value(windhover::sitl::PayloadProfile payload,
                                  windhover::estimation::Mode est, Kind kind, std::size_t cell) {
  if (payload != windhover::sitl::PayloadProfile::kStep ||
      est != windhover::estimation::Mode::kNominal) {
    return std::nullopt;
  }
  for (const auto& row : windhover::paper::kPidPayloadStep) {
    if (row.kind == kind) return cell < 4 ? row.mse[cell] : row.max[cell - 4];
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"windhover-campaign: fly the six trajectories of the paper with each estimator "
               "under one disturbance and print the tables (ours, and the paper's value where "
               "it has one)."};
  std::string payload = "step";
  std::vector<std::string> estimators = {"nominal", "oracle"};
  double duration_s = 15.0;
  std::string esc = "reversible";
  bool json = false;
  app.add_option("--payload", payload, "payload profile: none, step (34), sine (35)")
      ->check(CLI::IsMember({"none", "step", "sine"}))
      ->capture_default_str();
  app.add_option("--estimators", estimators, "estimators to fly, comma separated")
      ->delimiter(',')
      ->check(CLI::IsMember({"nominal", "oracle"}))
      ->capture_default_str();
  app.add_option("--duration", duration_s, "flight time [s]")
      ->check(CLI::Range(0.01, 3600.0))
      ->capture_default_str();
  app.add_option("--esc", esc, "ESC model: reversible or forward-only (see docs/model.md)")
      ->check(CLI::IsMember({"reversible", "forward-only"}))
      ->capture_default_str();
  app.add_flag("--json", json, "print one JSON object on stdout instead of Markdown tables");
  CLI11_PARSE(app, argc, argv);

  wt::Scenario base;
  base.payload = *windhover::sitl::payload_from_name(payload);
  base.duration_s = duration_s;
  base.vehicle.reversible_rotors = esc == "reversible";

  nlohmann::json out;
  out["payload"] = payload;
  out["duration_s"] = duration_s;
  out["esc"] = esc;
  out["runs"] = nlohmann::json::array();
  struct Run {
    Kind kind;
    windhover::estimation::Mode est;
    std::array<double, 8> v;
  };
  std::vector<Run> runs;
  for (const std::string& e : estimators) {
    const auto mode = *windhover::estimation::mode_from_name(e);
    for (Kind k : windhover::trajectory::kAllKinds) {
      wt::Scenario sc = base;
      sc.trajectory = k;
      sc.estimator = mode;
      const wt::RunResult r = wt::run_scenario(sc);
      runs.push_back({k, mode, cells(r.metrics)});
      nlohmann::json j;
      j["trajectory"] = std::string(windhover::trajectory::name(k));
      j["estimator"] = e;
      for (std::size_t i = 0; i < 8; ++i) {
        j[kKeys[i]] = runs.back().v[i];
        if (auto p = paper_value(base.payload, mode, k, i)) j["paper"][kKeys[i]] = *p;
      }
      out["runs"].push_back(j);
    }
  }
  if (json) {
    std::printf("%s\n", out.dump().c_str());
    return 0;
  }
  for (int table = 0; table < 2; ++table) {
    std::printf("\n%s of the tracking error, payload %s, %s ESCs, %.0f s (ours; paper in brackets)\n\n",
                table == 0 ? "MSE" : "MAX", payload.c_str(), esc.c_str(), duration_s);
    std::printf("| trajectory | estimator | %s_x | %s_y | %s_z | %s_T |\n",
                table == 0 ? "MSE" : "MAX", table == 0 ? "MSE" : "MAX", table == 0 ? "MSE" : "MAX",
                table == 0 ? "MSE" : "MAX");
    std::printf("|---|---|---:|---:|---:|---:|\n");
    for (const Run& r : runs) {
      std::printf("| %s | %s |", std::string(windhover::trajectory::name(r.kind)).c_str(),
                  std::string(windhover::estimation::name(r.est)).c_str());
      for (std::size_t c = 0; c < 4; ++c) {
        const std::size_t i = static_cast<std::size_t>(table) * 4 + c;
        if (auto p = paper_value(base.payload, r.est, r.kind, i)) {
          std::printf(" %.4f (%.4f) |", r.v[i], *p);
        } else {
          std::printf(" %.4f |", r.v[i]);
        }
      }
      std::printf("\n");
    }
  }
  return 0;
}
