#include "tools/train/options.hpp"

#include <CLI/CLI.hpp>

#include "tools/lib/cli/checks.hpp"

#include <cstdio>

#include "tools/lib/cli/scenario_cli.hpp"

namespace windhover::tools {

CliParse parse_train_options(int argc, const char* const* argv, TrainOptions& o) {
  CLI::App app{
      "windhover-train: train the neural estimators (payload mass, wind disturbance X and Y) "
      "offline on recorded flights and write a weights file for `windhover-sim --weights`.\n"
      "Each FLIGHT.csv is the per-tick log of `windhover-sim --csv`. For every control period "
      "the tool rebuilds what the firmware's estimator bank sees (mean acceleration "
      "(v[k+1]-v[k])/Ts, attitude at both ends, u1 of the RawCommand values sent, the mass "
      "estimate the controller used), builds the networks' inputs as the bank does, computes "
      "the targets with the firmware's parameter models, and trains each network with the "
      "firmware's batch Levenberg-Marquardt on all valid samples. The default vehicle "
      "parameters (control/vehicle.hpp) are assumed."};
  app.add_option("flights", o.csv_paths, "recorded flights (windhover-sim --csv output)")
      ->required()
      ->type_name("FLIGHT.csv")
      ->check(file_name());
  app.add_option("-o,--out", o.out_path, "weights file to write")->required()->type_name("FILE");
  app.add_option("--epochs", o.epochs, "maximum accepted LM steps per network (the firmware uses 15)")
      ->transform(int_range(1, 100000))
      ->capture_default_str();
  app.add_option("--seed", o.seed, "seed of the networks' initial weights (Nguyen-Widrow)")
      ->transform(whole_number(0, UINT64_MAX - 2))  // seed + 2 is the last network's
      ->capture_default_str();
  app.add_option("--from", o.from_s, "use only the periods from this time on [s]")
      ->check(finite_range(0.0, 1e9))
      ->capture_default_str();
  app.add_option("--to", o.to_s, "... and up to this time [s] (default: the end)")
      ->check(finite_range(0.0, 1e9));
  app.add_flag("--json", o.json, "print one JSON summary object on stdout");
  for (const char* flag : {"--out"}) app.get_option(flag)->check(file_name());
  CliParse p = parse_cli(app, argc, argv);
  if (!p.run) return p;
  o.given_to = app.count("--to") != 0;
  if (o.given_to && o.to_s <= o.from_s) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "windhover-train: --to %g must be later than --from %g (the window is empty)",
                  o.to_s, o.from_s);
    return cli_error(2, msg);
  }
  return p;
}

}  // namespace windhover::tools
