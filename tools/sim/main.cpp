// windhover-sim: one SITL flight in-process (firmware + plant on the in-memory CAN bus).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "firmware/app/flight_task.hpp"
#include "tools/lib/io/csv_log.hpp"
#include "tools/lib/io/input_file.hpp"
#include "tools/lib/io/output_file.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"
#include "tools/lib/cli/scenario_cli.hpp"
#include "tools/sim/options.hpp"
#include "tools/lib/runner/summary.hpp"
#include "tools/lib/io/trace_writer.hpp"
#include "tools/lib/io/weights_file.hpp"
#include "tools/lib/io/trace_header.hpp"

namespace wt = windhover::tools;

int main(int argc, char** argv) {
  wt::SimOptions o;
  if (const wt::CliParse p = wt::parse_sim_options(argc, argv, o); !p.run) return wt::finish(p);
  const wt::Scenario& sc = o.scenario;
  const std::string& csv_path = o.csv_path;
  const std::string& trace_path = o.trace_path;
  const bool json = o.json;
  const std::string& weights_path = o.weights_path;
  const std::string& save_weights_path = o.save_weights_path;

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

  // Every output path is checked before the flight: a bad one means no flight and no files.
  if (std::string error; !wt::check_output_paths(
          {{"--scenario", o.scenario_path}, {"--weights", weights_path}},
          {{"--csv", csv_path}, {"--trace", trace_path}, {"--save-weights", save_weights_path}}, error)) {
    std::fprintf(stderr, "windhover-sim: cannot write %s\n", error.c_str());
    return 2;
  }
  std::unique_ptr<wt::CsvLog> csv;
  if (!csv_path.empty()) {
    csv = std::make_unique<wt::CsvLog>(csv_path);
    if (!csv->ok()) {
      std::fprintf(stderr, "windhover-sim: cannot write --csv %s\n", csv->error().c_str());
      return 2;
    }
  }
  std::unique_ptr<wt::TraceWriter> trace;
  if (!trace_path.empty()) {
    trace = std::make_unique<wt::TraceWriter>(trace_path, "vcan0");
    // The scenario, for windhover-replay (canplayer skips comment lines).
    if (!trace->ok() || !trace->comment(wt::trace_header(sc))) {
      std::fprintf(stderr, "windhover-sim: cannot write --trace %s\n", trace->error().c_str());
      return 2;
    }
  }

  wt::RunResult r;
  wt::EstimatorWeights end_weights;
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
      end_weights = wt::weights_of(bank);
      end_weights.provenance = wt::sim_weights_provenance(sc, weights_path);
    }
  }
  // The report first: a failing standard output leaves no file (the partials are discarded).
  if (json) {
    wt::print_run_json(stdout, sc, r);
  } else {
    wt::print_metrics_table(stdout, "windhover-sim", sc, r.metrics);
    std::printf("  guards: tilt %llu, roll %llu, pitch %llu; saturated rotor-samples %llu; "
                "ESC timeouts %llu\n",
                static_cast<unsigned long long>(r.fc.tilt_singular),
                static_cast<unsigned long long>(r.fc.roll_guarded),
                static_cast<unsigned long long>(r.fc.pitch_guarded),
                static_cast<unsigned long long>(r.fc.saturated_rotors),
                static_cast<unsigned long long>(r.esc_timeouts));
    wt::print_estimator_training(stdout, sc, r);
  }
  if (!wt::stdout_ok("windhover-sim")) return 2;
  // The files appear under their names only now, each complete (output_file.hpp); if one of
  // them cannot be written, those of this run already in place are removed again.
  std::vector<std::string> published;
  const auto refuse = [&published](const char* flag, const std::string& why) {
    std::fprintf(stderr, "windhover-sim: cannot write %s %s\n", flag, why.c_str());
    for (const std::string& p : published) {
      std::error_code ec;
      if (!wt::is_special_file(p)) std::filesystem::remove(p, ec);
    }
    return 2;
  };
  if (csv) {
    if (!csv->close()) return refuse("--csv", csv->error());
    published.push_back(csv_path);
  }
  if (trace) {
    if (!trace->close()) return refuse("--trace", trace->error());
    published.push_back(trace_path);
  }
  if (!save_weights_path.empty()) {
    std::string error;
    if (!wt::write_weights_file(save_weights_path, end_weights, error)) return refuse("--save-weights", error);
  }
  return 0;
}
