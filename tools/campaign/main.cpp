// windhover-campaign: scenarios x estimators x seeds. With no scenario file it flies the
// paper's grid (tools/scenarios/paper/*.toml: Tables 3-6, the sine experiments and the
// undisturbed baseline), with the paper's value beside each cell where it publishes one.
// Cases run in parallel (--jobs), each result is kept as a file (--out) so an interrupted
// campaign resumes, and a grid can be cut into deterministic slices (--shard) that --merge
// combines into the summary a single run gives.
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tools/io/output_file.hpp"
#include "tools/campaign/case_store.hpp"
#include "tools/campaign/summary_writer.hpp"
#include "tools/campaign/campaign.hpp"
#include "tools/campaign/options.hpp"
#include "tools/scenario/scenario_file.hpp"

namespace wt = windhover::tools;
namespace fs = std::filesystem;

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
  cfg.all_seeds = all_seeds;
  if (o.given_plant_scale) cfg.plant_scale = o.plant_scale;
  // Flags given on the command line win over the files' [campaign] grid.
  const bool grid_flags = o.given_grid;
  std::vector<std::vector<wt::CampaignCase>> cases;
  std::vector<const wt::CampaignCase*> flat;
  for (std::size_t i = 0; i < todo.size(); ++i) {
    wt::CampaignConfig c = cfg;
    c.override_grid = grid_flags;
    cases.push_back(wt::campaign_cases(todo[i], i, c));
  }
  for (const auto& v : cases) {
    for (const wt::CampaignCase& c : v) flat.push_back(&c);
  }
  const wt::RunSettings settings{cfg.duration_s, cfg.reversible_rotors, all_seeds, cfg.plant_scale,
                                 cfg.mass_handover};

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

  // Results in flat order; a case's result comes from a case file (resume, merge) or a flight.
  std::vector<std::optional<wt::CaseResult>> results(flat.size());
  std::size_t reused = 0;
  if (!merge_dirs.empty()) {
    std::size_t missing = 0;
    for (std::size_t i = 0; i < flat.size(); ++i) {
      for (const std::string& d : merge_dirs) {
        if (auto r = wt::load_case(d, *flat[i], todo[flat[i]->experiment], settings)) {
          results[i] = r;
          break;
        }
      }
      if (!results[i]) {
        if (missing < 5) std::fprintf(stderr, "windhover-campaign: --merge: no result for case %s\n", flat[i]->id.c_str());
        ++missing;
      }
    }
    if (missing > 0) {
      std::fprintf(stderr, "windhover-campaign: --merge: %zu of %zu cases missing (a shard not run or not finished?)\n",
                   missing, flat.size());
      return 1;
    }
  } else {
    std::vector<std::size_t> mine;
    for (std::size_t i = 0; i < flat.size(); ++i) {
      if (shard && i % shard->n != shard->k - 1) continue;
      if (!out_dir.empty()) {
        if (auto r = wt::load_case(out_dir, *flat[i], todo[flat[i]->experiment], settings)) {
          results[i] = r;
          ++reused;
          continue;
        }
      }
      mine.push_back(i);
    }
    if (!out_dir.empty()) {
      std::error_code ec;
      fs::create_directories(fs::path(out_dir) / "cases", ec);
      if (ec) {
        std::fprintf(stderr, "windhover-campaign: --out %s: %s\n", out_dir.c_str(), ec.message().c_str());
        return 1;
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> done{0};
    std::atomic<bool> write_failed{false};
    std::mutex err_mutex;
    auto worker = [&] {
      for (;;) {
        const std::size_t j = next.fetch_add(1);
        if (j >= mine.size()) return;
        const std::size_t i = mine[j];
        const wt::CaseResult r = wt::run_case(*flat[i]);
        results[i] = r;
        if (!out_dir.empty()) {
          std::string err;
          if (!wt::store_case(out_dir, *flat[i], todo[flat[i]->experiment], settings, r, err)) {
            const std::lock_guard<std::mutex> lock(err_mutex);
            std::fprintf(stderr, "windhover-campaign: %s\n", err.c_str());
            write_failed = true;
          }
        }
        ++done;
      }
    };
    const unsigned n_threads = static_cast<unsigned>(std::min<std::size_t>(jobs, std::max<std::size_t>(1, mine.size())));
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < n_threads; ++t) pool.emplace_back(worker);
    // Progress: a status line kept up to date on a terminal, else a line every 10 s (a log).
    constexpr int kLogEvery = 40;  // polls of 250 ms
    for (int poll = 1; done.load() < mine.size(); ++poll) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      if (!tty && poll % kLogEvery != 0) continue;
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::size_t d = done.load();
      const double rate = el > 0 ? static_cast<double>(d) / el : 0.0;
      const double left = rate > 0 ? static_cast<double>(mine.size() - d) / rate : 0.0;
      std::fprintf(stderr, tty ? "\r%zu/%zu cases, %.1f cases/s, %.0f s left   "
                               : "windhover-campaign: %zu/%zu cases, %.1f cases/s, %.0f s left\n",
                   d + reused, mine.size() + reused, rate, left);
      std::fflush(stderr);
    }
    if (tty) std::fprintf(stderr, "\r\033[K");
    for (std::thread& t : pool) t.join();
    if (write_failed) return 1;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (tty || stats) {
      double sim = 0.0;
      for (std::size_t i : mine) sim += results[i]->sim_s;
      std::fprintf(stderr,
                   "windhover-campaign: %zu cases flown, %zu reused, %u jobs: %.1f s wall, %.0f simulated s, %.0f "
                   "simulated s per wall s\n",
                   mine.size(), reused, n_threads, wall, sim, wall > 0 ? sim / wall : 0.0);
    }
    if (shard) {
      std::fprintf(stderr, "windhover-campaign: shard %zu/%zu done (%zu cases in %s); combine the shards with --merge\n",
                   shard->k, shard->n, mine.size() + reused, out_dir.c_str());
      return 0;
    }
  }

  // The summary, from the results in case order (the same arithmetic whatever the source).
  wt::Summary summary;
  std::size_t at = 0;
  for (std::size_t e = 0; e < todo.size(); ++e) {
    std::vector<wt::CaseResult> rs;
    for (std::size_t c = 0; c < cases[e].size(); ++c) rs.push_back(*results[at++]);
    summary.experiments.push_back({todo[e], wt::campaign_rows(todo[e], cases[e], rs), cases[e]});
  }
  if (!out_dir.empty()) {
    std::string err;
    if (!wt::write_summary_files(out_dir, summary, err)) {
      std::fprintf(stderr, "windhover-campaign: %s\n", err.c_str());
      return 1;
    }
  }
  if (json) {
    std::printf("%s\n", wt::summary_json(summary).dump().c_str());
  } else {
    std::fputs(wt::summary_markdown(summary).c_str(), stdout);
  }
  return wt::stdout_ok("windhover-campaign") ? 0 : 1;
}
