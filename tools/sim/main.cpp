// windhover-sim: one SITL flight in-process (firmware + plant on the in-memory CAN bus).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "tools/common/csv_log.hpp"
#include "tools/common/scenario.hpp"
#include "tools/common/scenario_cli.hpp"
#include "tools/common/summary.hpp"
#include "tools/common/trace_writer.hpp"

namespace wt = windhover::tools;

int main(int argc, char** argv) {
  CLI::App app{"windhover-sim: fly one SITL scenario in-process (firmware and plant on an "
               "in-memory CAN bus, lockstep) and print the tracking-error metrics."};
  wt::ScenarioFlags flags;
  std::string csv_path;
  std::string trace_path;
  bool json = false;

  wt::add_scenario_flags(app, flags);
  app.add_option("--csv", csv_path, "write per-tick states, references, commands to FILE");
  app.add_option("--trace", trace_path, "write the bus traffic as a candump log to FILE");
  app.add_flag("--json", json, "print one JSON summary object on stdout");
  CLI11_PARSE(app, argc, argv);
  const wt::Scenario sc = wt::to_scenario(flags);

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
