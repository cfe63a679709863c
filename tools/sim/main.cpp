// windhover-sim: one SITL flight in-process (firmware + plant on the in-memory CAN bus).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>
#include <memory>
#include <string>

#include "tools/common/csv_log.hpp"
#include "tools/common/scenario.hpp"
#include "tools/common/trace_writer.hpp"

namespace wt = windhover::tools;
using windhover::trajectory::Kind;

namespace {

nlohmann::json to_json(const wt::Scenario& sc, const wt::RunResult& r) {
  const wt::Metrics& m = r.metrics;
  nlohmann::json j;
  j["trajectory"] = std::string(windhover::trajectory::name(sc.trajectory));
  j["payload"] = std::string(windhover::sitl::name(sc.payload));
  j["estimator"] = std::string(windhover::estimation::name(sc.estimator));
  j["esc"] = sc.vehicle.reversible_rotors ? "reversible" : "forward-only";
  j["seed"] = sc.seed;
  j["duration_s"] = sc.duration_s;
  j["samples"] = m.samples;
  j["mse_x"] = m.mse_x;
  j["mse_y"] = m.mse_y;
  j["mse_z"] = m.mse_z;
  j["mse_t"] = m.mse_t;
  j["max_x"] = m.max_x;
  j["max_y"] = m.max_y;
  j["max_z"] = m.max_z;
  j["max_t"] = m.max_t;
  j["counters"] = {
      {"snapshots", r.fc.snapshots},         {"missed_snapshots", r.fc.missed_snapshots},
      {"rejected_frames", r.fc.rejected_frames}, {"tilt_singular", r.fc.tilt_singular},
      {"roll_guarded", r.fc.roll_guarded},   {"pitch_guarded", r.fc.pitch_guarded},
      {"saturated_rotors", r.fc.saturated_rotors}, {"clipped_commands", r.fc.clipped_commands},
      {"sensor_clipped_fields", r.plant.clipped_fields}, {"esc_commands", r.plant.commands},
      {"esc_timeouts", r.esc_timeouts},      {"bus_frames", r.bus_frames},
      {"rx_overflows", r.rx_overflows}};
  return j;
}

void print_table(const wt::Scenario& sc, const wt::RunResult& r) {
  const wt::Metrics& m = r.metrics;
  std::printf("windhover-sim: %s, payload %s, estimator %s, %.2f s (%llu samples)\n",
              std::string(windhover::trajectory::name(sc.trajectory)).c_str(),
              std::string(windhover::sitl::name(sc.payload)).c_str(),
              std::string(windhover::estimation::name(sc.estimator)).c_str(), sc.duration_s,
              static_cast<unsigned long long>(m.samples));
  std::printf("  %-6s %12s %12s %12s %12s\n", "", "x", "y", "z", "T");
  std::printf("  %-6s %12.4f %12.4f %12.4f %12.4f\n", "MSE", m.mse_x, m.mse_y, m.mse_z, m.mse_t);
  std::printf("  %-6s %12.4f %12.4f %12.4f %12.4f\n", "MAX", m.max_x, m.max_y, m.max_z, m.max_t);
  std::printf("  (MSE_T is the mean Euclidean error (24); see docs/results.md)\n");
  std::printf("  guards: tilt %llu, roll %llu, pitch %llu; saturated rotor-samples %llu; "
              "ESC timeouts %llu\n",
              static_cast<unsigned long long>(r.fc.tilt_singular),
              static_cast<unsigned long long>(r.fc.roll_guarded),
              static_cast<unsigned long long>(r.fc.pitch_guarded),
              static_cast<unsigned long long>(r.fc.saturated_rotors),
              static_cast<unsigned long long>(r.esc_timeouts));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"windhover-sim: fly one SITL scenario in-process (firmware and plant on an "
               "in-memory CAN bus, lockstep) and print the tracking-error metrics."};
  wt::Scenario sc;
  std::vector<std::string> trajectory_names;
  for (Kind k : windhover::trajectory::kAllKinds) {
    trajectory_names.emplace_back(windhover::trajectory::name(k));
  }
  std::string trajectory = "helical-lemniscate";
  std::string payload = "step";
  std::string estimator = "nominal";
  std::string esc = "reversible";
  std::string csv_path;
  std::string trace_path;
  bool json = false;

  app.add_option("--trajectory", trajectory, "reference trajectory, eqs. (25)-(30)")
      ->check(CLI::IsMember(trajectory_names))
      ->capture_default_str();
  app.add_option("--payload", payload, "payload profile: none, step (34), sine (35)")
      ->check(CLI::IsMember({"none", "step", "sine"}))
      ->capture_default_str();
  app.add_option("--estimator", estimator,
                 "nominal (model mass, no disturbance) or oracle (true values from the plant)")
      ->check(CLI::IsMember({"nominal", "oracle"}))
      ->capture_default_str();
  app.add_option("--esc", esc,
                 "ESC model: reversible (the paper's unconstrained u1..u4) or forward-only")
      ->check(CLI::IsMember({"reversible", "forward-only"}))
      ->capture_default_str();
  app.add_option("--seed", sc.seed, "seed of the stochastic models")->capture_default_str();
  app.add_option("--duration", sc.duration_s, "flight time [s]")
      ->check(CLI::Range(0.01, 3600.0))
      ->capture_default_str();
  app.add_option("--csv", csv_path, "write per-tick states, references, commands to FILE");
  app.add_option("--trace", trace_path, "write the bus traffic as a candump log to FILE");
  app.add_flag("--json", json, "print one JSON summary object on stdout");
  CLI11_PARSE(app, argc, argv);
  // The checks above admit only names these lookups know.
  sc.trajectory = *windhover::trajectory::from_name(trajectory);
  sc.payload = *windhover::sitl::payload_from_name(payload);
  sc.estimator = *windhover::estimation::mode_from_name(estimator);
  sc.vehicle.reversible_rotors = esc == "reversible";

  std::unique_ptr<wt::CsvLog> csv;
  if (!csv_path.empty()) {
    csv = std::make_unique<wt::CsvLog>(csv_path);
    if (!csv->ok()) {
      std::fprintf(stderr, "windhover-sim: cannot write --csv %s\n", csv_path.c_str());
      return 2;
    }
  }
  std::unique_ptr<wt::TraceWriter> trace;
  if (!trace_path.empty()) {
    trace = std::make_unique<wt::TraceWriter>(trace_path, "vcan0");
    if (!trace->ok()) {
      std::fprintf(stderr, "windhover-sim: cannot write --trace %s\n", trace_path.c_str());
      return 2;
    }
  }

  const wt::RunResult r = wt::run_scenario(sc, csv.get(), trace.get());
  if ((csv && !csv->close()) || (trace && !trace->close())) {
    std::fprintf(stderr, "windhover-sim: error writing output files\n");
    return 2;
  }
  if (json) {
    std::printf("%s\n", to_json(sc, r).dump().c_str());
  } else {
    print_table(sc, r);
  }
  return 0;
}
