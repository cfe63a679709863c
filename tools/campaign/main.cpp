// windhover-campaign: scenarios x estimators x seeds. With no scenario file it flies the
// paper's grid (tools/scenarios/paper/*.toml: Tables 3-6, the sine experiments and the
// undisturbed baseline), with the paper's value beside each cell where it publishes one.
// Cases run in parallel (--jobs), each result is kept as a file (--out) so an interrupted
// campaign resumes, and a grid can be cut into deterministic slices (--shard) that --merge
// combines into the summary a single run gives.
#include <unistd.h>

#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tools/lib/io/output_file.hpp"
#include "tools/lib/campaign/campaign.hpp"
#include "tools/lib/campaign/campaign_run.hpp"
#include "tools/lib/campaign/summary_writer.hpp"
#include "tools/campaign/options.hpp"
#include "tools/lib/scenario/scenario_file.hpp"

namespace wt = windhover::tools;

int main(int argc, char** argv) {
  wt::CampaignOptions o;
  if (const wt::CliParse p = wt::parse_campaign_options(argc, argv, o); !p.run) return wt::finish(p);
  const std::vector<std::string>& files = o.files;
  const std::vector<std::string>& experiments = o.experiments;
  const std::string& payload = o.payload;
  const std::string& wind = o.wind;
  const std::vector<std::string>& estimators = o.estimators;
  const unsigned seeds = o.seeds;
  const bool json = o.json;
  const bool all_seeds = o.all_seeds;
  const unsigned jobs = o.jobs;
  const std::string& out_dir = o.out_dir;
  const std::string& shard_text = o.shard_text;
  const std::vector<std::string>& merge_dirs = o.merge_dirs;
  const bool stats = o.stats;

  const bool tty = isatty(STDERR_FILENO) == 1;
  std::vector<wt::Experiment> todo;
  try {
    if (!files.empty()) {
      for (const std::string& f : files) todo.push_back(wt::load_experiment(f));
    } else if (o.given_payload_or_wind) {  // not with --experiments (parse_campaign_options)
      wt::Experiment e;
      e.payload = windhover::sitl::payload_from_name(payload.empty() ? "none" : payload).value();
      e.wind = windhover::sitl::wind_from_name(wind.empty() ? "none" : wind).value();
      e.name = "payload-" + std::string(windhover::sitl::name(e.payload)) + "+wind-" +
               std::string(windhover::sitl::name(e.wind));
      for (const wt::Experiment& p : wt::paper_experiments()) {
        if (p.payload.profile == e.payload.profile && p.wind.profile == e.wind.profile) e = p;
      }
      todo.push_back(e);
    } else if (experiments.empty()) {
      todo = wt::paper_experiments();
    } else {
      for (const std::string& n : experiments) {
        auto e = wt::experiment_from_name(n);
        if (!e) {
          std::fprintf(stderr, "windhover-campaign: --experiments: unknown experiment \"%s\"\n", n.c_str());
          return 2;
        }
        todo.push_back(*e);
      }
    }
  } catch (const wt::ScenarioFileError& e) {
    std::fprintf(stderr, "windhover-campaign: %s\n", e.what());
    return 2;
  }

  wt::CampaignConfig cfg;
  cfg.estimators.clear();
  for (const std::string& e : estimators) cfg.estimators.push_back(*windhover::estimation::mode_from_name(e));
  cfg.seeds.clear();
  for (unsigned s = 1; s <= seeds; ++s) cfg.seeds.push_back(s);
  if (o.given_duration) cfg.duration_s = o.duration_s;
  if (o.given_esc) cfg.reversible_rotors = o.esc == "reversible";
  if (o.given_mass_handover) cfg.mass_handover = o.mass_handover == "on";
  if (o.given_bootstrap) cfg.bootstrap = windhover::estimation::bootstrap_from_name(o.bootstrap);
  if (o.given_sensors) cfg.sensors = windhover::sitl::sensor_profile_from_name(o.sensors);
  cfg.all_seeds = all_seeds;
  if (o.given_plant_scale) cfg.plant_scale = o.plant_scale;
  const wt::CampaignPlan plan = wt::plan_campaign(std::move(todo), cfg, o.given_grid);

  std::optional<wt::Shard> shard;
  if (!shard_text.empty()) {
    shard = wt::parse_shard(shard_text);
    if (out_dir.empty()) {
      std::fprintf(stderr, "windhover-campaign: --shard needs --out (the slice's case files are what --merge reads)\n");
      return 2;
    }
    if (!merge_dirs.empty()) {
      std::fprintf(stderr, "windhover-campaign: --shard and --merge exclude each other\n");
      return 2;
    }
  }

  wt::RunControl ctl{jobs, out_dir, shard, merge_dirs, stats, tty};
  std::vector<std::optional<wt::CaseResult>> results;
  switch (wt::collect_results(plan, ctl, results)) {
    case wt::RunOutcome::kComplete: break;
    case wt::RunOutcome::kShardDone: return 0;
    case wt::RunOutcome::kFailed: return 1;
  }
  const wt::Summary summary = wt::summarize_campaign(plan, results);
  if (!out_dir.empty()) {
    std::string err;
    if (!wt::write_summary_files(out_dir, summary, err)) {
      std::fprintf(stderr, "windhover-campaign: %s\n", err.c_str());
      return 1;
    }
  }
  if (json) {
    wt::print_summary_json(stdout, summary);
  } else {
    std::fputs(wt::summary_markdown(summary).c_str(), stdout);
  }
  return wt::stdout_ok("windhover-campaign") ? 0 : 2;
}
