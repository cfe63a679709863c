// windhover-sim: one SITL flight in-process (firmware + plant on the in-memory CAN bus).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "tools/io/csv_log.hpp"
#include "tools/runner/lockstep_flight.hpp"
#include "tools/cli/scenario_cli.hpp"
#include "tools/runner/summary.hpp"
#include "tools/io/trace_writer.hpp"
#include "tools/io/weights_file.hpp"
#include "tools/replay/trace_header.hpp"

namespace wt = windhover::tools;

int main(int argc, char** argv) {
  CLI::App app{"windhover-sim: fly one SITL scenario in-process (firmware and plant on an "
               "in-memory CAN bus, lockstep) and print the tracking-error metrics."};
  wt::ScenarioFlags flags;
  std::string csv_path;
  std::string trace_path;
  bool json = false;
  std::string weights_path;
  std::string save_weights_path;

  wt::add_scenario_flags(app, flags);
  app.add_option("--csv", csv_path, "write per-tick states, references, commands to FILE");
  app.add_option("--trace", trace_path,
                 "write the bus traffic as a candump log to FILE, after a '# windhover-trace' header "
                 "line with the scenario (windhover-replay reads it)");
  app.add_flag("--json", json, "print one JSON summary object on stdout");
  app.add_option("--weights", weights_path,
                 "start the neuro estimators from the networks in FILE (windhover-train or "
                 "--save-weights output): ready at the first tick, no 2 s collection");
  app.add_option("--save-weights", save_weights_path,
                 "write the neuro estimators' networks at the end of the flight to FILE");
  CLI11_PARSE(app, argc, argv);
  const wt::Scenario sc = wt::to_scenario(flags);

  // Weights are checked before anything is written or flown: a bad file means no flight.
  const bool with_weights = !weights_path.empty() || !save_weights_path.empty();
  if (with_weights && sc.estimator != windhover::estimation::Mode::kNeuro) {
    std::fprintf(stderr, "windhover-sim: --weights and --save-weights need --estimator neuro\n");
    return 2;
  }
  wt::EstimatorWeights start_weights;
  if (!weights_path.empty()) {
    std::string error;
    if (!wt::read_weights_file(weights_path, start_weights, error)) {
      std::fprintf(stderr, "windhover-sim: --weights %s\n", error.c_str());
      return 2;
    }
  }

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
    // The scenario, for windhover-replay (canplayer skips comment lines).
    if (!trace->ok() || !trace->comment(wt::trace_header(sc))) {
      std::fprintf(stderr, "windhover-sim: cannot write --trace %s\n", trace_path.c_str());
      return 2;
    }
  }

  wt::RunResult r;
  {
    // The flight's task is reachable before the first tick (load weights) and after the last.
    const auto flight = std::make_unique<wt::LockstepFlight>(sc);
    windhover::estimation::EstimatorBank& bank = flight->task().estimator().bank();
    std::string error;
    if (!weights_path.empty() && !wt::apply_weights(start_weights, bank, error)) {
      std::fprintf(stderr, "windhover-sim: --weights %s: %s\n", weights_path.c_str(), error.c_str());
      return 2;
    }
    r = flight->run(csv.get(), trace.get());
    if (!save_weights_path.empty()) {
      const bool ready[3] = {bank.mass().ready(), bank.dist_x().ready(), bank.dist_y().ready()};
      const char* names[3] = {"mass", "dist_x", "dist_y"};
      for (int i = 0; i < 3; ++i) {
        if (!ready[i]) {
          // A network still collecting or in its offline training holds untrained weights.
          std::fprintf(stderr,
                       "windhover-sim: --save-weights %s: the %s network is not trained at the "
                       "end of the flight (still collecting or in its offline training, or reset); not written\n",
                       save_weights_path.c_str(), names[i]);
          return 2;
        }
      }
      wt::EstimatorWeights end_weights = wt::weights_of(bank);
      end_weights.provenance = {{"tool", "windhover-sim"},
                                {"scenario", wt::scenario_json(sc)},
                                {"started_from", weights_path}};
      if (!wt::write_weights_file(save_weights_path, end_weights, error)) {
        std::fprintf(stderr, "windhover-sim: --save-weights %s\n", error.c_str());
        return 2;
      }
    }
  }
  if ((csv && !csv->close()) || (trace && !trace->close())) {
    std::fprintf(stderr, "windhover-sim: error writing output files\n");
    return 2;
  }
  if (json) {
    std::printf("%s\n", wt::run_json(sc, r).dump().c_str());
  } else {
    wt::print_metrics_table(stdout, "windhover-sim", sc, r.metrics);
    std::printf("  guards: tilt %llu, roll %llu, pitch %llu; saturated rotor-samples %llu; "
                "ESC timeouts %llu\n",
                static_cast<unsigned long long>(r.fc.tilt_singular),
                static_cast<unsigned long long>(r.fc.roll_guarded),
                static_cast<unsigned long long>(r.fc.pitch_guarded),
                static_cast<unsigned long long>(r.fc.saturated_rotors),
                static_cast<unsigned long long>(r.esc_timeouts));
  }
  return 0;
}
