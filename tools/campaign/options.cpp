#include "tools/campaign/options.hpp"

#include <CLI/CLI.hpp>

#include "tools/lib/cli/checks.hpp"

#include "tools/lib/campaign/campaign_run.hpp"

#include <algorithm>
#include <exception>
#include <thread>

#include "firmware/estimation/bootstrap.hpp"
#include "firmware/estimation/mode.hpp"
#include "tools/lib/cli/scenario_cli.hpp"
#include "tools/lib/scenario/names.hpp"

namespace windhover::tools {

CliParse parse_campaign_options(int argc, const char* const* argv, CampaignOptions& o) {
  CLI::App app{"windhover-campaign: fly scenarios x estimators x seeds and print the tables (the "
               "paper's Tables 3-6 in its layout, ours as mean and spread over the seeds, the "
               "paper's value in brackets). With no scenario file: the paper's grid, "
               "tools/scenarios/paper/*.toml."};
  o.estimators.assign(estimation::kModeNames.begin(), estimation::kModeNames.end());
  o.jobs = std::max(1u, std::thread::hardware_concurrency());
  app.add_option("scenarios,--scenario", o.files, "scenario files (docs/scenario-format.md); each is one experiment")
      ->check(file_name());  // read (and refused, exit 2) by the one input reader
  auto* experiments_opt =
      app.add_option("--experiments", o.experiments,
                     "the paper's experiments to fly, comma separated (default: all of them): undisturbed, "
                     "payload-step, payload-sine, wind-step, wind-sine")
          ->delimiter(',');
  auto* payload_opt = app.add_option("--payload", o.payload, "fly one custom experiment: payload none, step, sine")
                          ->check(CLI::IsMember(command_line_names(sitl::kPayloadProfiles)));
  auto* wind_opt = app.add_option("--wind", o.wind, "fly one custom experiment: wind none, step, sine")
                       ->check(CLI::IsMember(command_line_names(sitl::kWindProfiles)));
  auto* estimators_opt = app.add_option("--estimators", o.estimators,
                                        "estimators to fly, comma separated (default: each file's [campaign] "
                                        "list, else all of them)")
                             ->delimiter(',')
                             ->check(CLI::IsMember(names_of(estimation::kModeNames)))
                             ->capture_default_str();
  auto* seeds_opt = app.add_option("--seeds", o.seeds,
                                   "seeds 1..N: the wind noise and the networks' initial weights (default: "
                                   "each file's [campaign] seeds, else 10)")
                        ->transform(int_range(1, 100000))
                        ->capture_default_str();
  auto* duration_opt = app.add_option("--duration", o.duration_s, "flight time [s] (default: each file's, 15 s in the paper's)")
                           ->check(finite_range(0.01, 3600.0));
  auto* handover_opt = app.add_option("--mass-handover", o.mass_handover,
                                      "on/off: bumpless Z-integrator hand-over when the trained mass "
                                      "estimate takes over (default: each file's, on)")
                           ->check(CLI::IsMember({"on", "off"}));
  std::string bootstrap_names;
  for (const std::string_view n : estimation::kBootstrapNames) {
    bootstrap_names += (bootstrap_names.empty() ? "" : ", ") + std::string(n);
  }
  auto* bootstrap_opt =
      app.add_option("--bootstrap", o.bootstrap,
                     "neuro: what supplies the estimates while the networks collect and train, " +
                         bootstrap_names + " (default: each file's, " +
                         std::string(estimation::name(estimation::kDefaultBootstrap)) + "; docs/estimators.md)")
          ->check(CLI::IsMember(names_of(estimation::kBootstrapNames)));
  auto* esc_opt = app.add_option("--esc", o.esc, "ESC model: reversible or forward-only (see docs/model.md)")
                      ->check(CLI::IsMember({"reversible", "forward-only"}));
  app.add_flag("--all-seeds", o.all_seeds,
               "fly every seed even where it changes nothing (no wind, no sensor noise, no network)");
  app.add_option("--jobs,-j", o.jobs, "flights in parallel (default: the machine's cores)")
      ->transform(int_range(1, 1024))
      ->capture_default_str();
  app.add_option("--out", o.out_dir,
                 "directory for one result file per case (cases/) and the summary (summary.md, .csv, "
                 ".json); cases already there are not flown again");
  app.add_option("--shard", o.shard_text,
                 "K/N: fly only slice K of N of the grid (case i when i mod N = K-1); needs --out")
      ->check([](const std::string& s) { return parse_shard(s) ? std::string() : std::string("expected K/N with 1 <= K <= N"); });
  app.add_option("--merge", o.merge_dirs, "combine the case files of these --out directories (shards) instead of flying")
      ->check(CLI::ExistingDirectory);
  app.add_flag("--stats", o.stats, "print cases, wall time and throughput on stderr (always on a terminal)");
  app.add_flag("--json", o.json, "print one JSON object on stdout instead of Markdown tables");
  add_plant_flags(app, o.plant_scale);
  add_sensors_flag(app, o.sensors);
  for (const char* flag : {"--out"}) app.get_option(flag)->check(file_name());
  CliParse p = parse_cli(app, argc, argv);
  if (!p.run) return p;

  o.given_experiments = experiments_opt->count() > 0;
  o.given_payload_or_wind = payload_opt->count() > 0 || wind_opt->count() > 0;
  o.given_grid = estimators_opt->count() > 0 || seeds_opt->count() > 0;
  o.given_duration = duration_opt->count() > 0;
  o.given_esc = esc_opt->count() > 0;
  o.given_mass_handover = handover_opt->count() > 0;
  o.given_bootstrap = bootstrap_opt->count() > 0;
  o.given_sensors = app.get_option("--sensors")->count() > 0;
  for (const char* flag : {"--plant-mass-scale", "--plant-inertia-scale", "--plant-thrust-scale",
                           "--plant-drag-scale", "--plant-arm-scale"}) {
    if (app.get_option(flag)->count() > 0) o.given_plant_scale = true;
  }
  if (!o.files.empty() && (o.given_experiments || o.given_payload_or_wind)) {
    return cli_error(2, "windhover-campaign: scenario files exclude --experiments/--payload/--wind");
  }
  if (o.files.empty() && o.given_payload_or_wind && o.given_experiments) {
    return cli_error(2, "windhover-campaign: --experiments and --payload/--wind exclude each other");
  }
  return p;
}

}  // namespace windhover::tools
