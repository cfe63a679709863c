#include "tools/sim/options.hpp"

#include <CLI/CLI.hpp>

#include "tools/lib/cli/scenario_cli.hpp"

namespace windhover::tools {

CliParse parse_sim_options(int argc, const char* const* argv, SimOptions& o) {
  CLI::App app{"windhover-sim: fly one SITL scenario in-process (firmware and plant on an "
               "in-memory CAN bus, lockstep) and print the tracking-error metrics."};
  ScenarioFlags flags;
  add_scenario_flags(app, flags);
  app.add_option("--csv", o.csv_path, "write per-tick states, references, commands to FILE");
  app.add_option("--trace", o.trace_path,
                 "write the bus traffic as a candump log to FILE, after a '# windhover-trace' header "
                 "line with the scenario (windhover-replay reads it)");
  app.add_flag("--json", o.json, "print one JSON summary object on stdout");
  app.add_option("--weights", o.weights_path,
                 "start the neuro estimators from the networks in FILE (windhover-train or "
                 "--save-weights output): ready at the first tick, no 2 s collection");
  app.add_option("--save-weights", o.save_weights_path,
                 "write the neuro estimators' networks at the end of the flight to FILE");
  for (const char* flag : {"--csv", "--trace", "--weights", "--save-weights"}) app.get_option(flag)->check(file_name());
  CliParse p = parse_cli(app, argc, argv);
  if (p.run) o.scenario = to_scenario(flags);
  o.scenario_path = flags.scenario_file;
  return p;
}

}  // namespace windhover::tools
