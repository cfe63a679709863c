#include "tools/lib/campaign/campaign_run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

namespace windhover::tools {

namespace fs = std::filesystem;

std::optional<Shard> parse_shard(const std::string& s) {
  const auto slash = s.find('/');
  if (slash == std::string::npos) return std::nullopt;
  try {
    std::size_t used = 0;
    Shard sh;
    sh.k = std::stoul(s.substr(0, slash), &used);
    if (used != slash) return std::nullopt;
    const std::string rest = s.substr(slash + 1);
    sh.n = std::stoul(rest, &used);
    if (used != rest.size() || sh.n < 1 || sh.k < 1 || sh.k > sh.n) return std::nullopt;
    return sh;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

CampaignPlan plan_campaign(std::vector<Experiment> experiments, const CampaignConfig& cfg, bool override_grid) {
  CampaignPlan plan;
  plan.experiments = std::move(experiments);
  for (std::size_t i = 0; i < plan.experiments.size(); ++i) {
    CampaignConfig c = cfg;
    c.override_grid = override_grid;
    plan.cases.push_back(campaign_cases(plan.experiments[i], i, c));
  }
  for (const auto& v : plan.cases) {
    for (const CampaignCase& c : v) plan.flat.push_back(&c);
  }
  plan.settings = RunSettings{cfg.duration_s, cfg.reversible_rotors, cfg.all_seeds, cfg.plant_scale, cfg.mass_handover,
                              cfg.sensors, cfg.bootstrap};
  return plan;
}

RunOutcome collect_results(const CampaignPlan& plan, const RunControl& ctl,
                           std::vector<std::optional<CaseResult>>& results) {
  const std::vector<const CampaignCase*>& flat = plan.flat;
  // Results in flat order; a case's result comes from a case file (resume, merge) or a flight.
  results.assign(flat.size(), std::nullopt);
  std::size_t reused = 0;
  if (!ctl.merge_dirs.empty()) {
    std::size_t missing = 0;
    for (std::size_t i = 0; i < flat.size(); ++i) {
      for (const std::string& d : ctl.merge_dirs) {
        if (auto r = load_case(d, *flat[i], plan.experiments[flat[i]->experiment], plan.settings)) {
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
      return RunOutcome::kFailed;
    }
  } else {
    std::vector<std::size_t> mine;
    for (std::size_t i = 0; i < flat.size(); ++i) {
      if (ctl.shard && i % ctl.shard->n != ctl.shard->k - 1) continue;
      if (!ctl.out_dir.empty()) {
        if (auto r = load_case(ctl.out_dir, *flat[i], plan.experiments[flat[i]->experiment], plan.settings)) {
          results[i] = r;
          ++reused;
          continue;
        }
      }
      mine.push_back(i);
    }
    if (!ctl.out_dir.empty()) {
      std::error_code ec;
      fs::create_directories(fs::path(ctl.out_dir) / "cases", ec);
      if (ec) {
        std::fprintf(stderr, "windhover-campaign: --out %s: %s\n", ctl.out_dir.c_str(), ec.message().c_str());
        return RunOutcome::kFailed;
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
        const CaseResult r = run_case(*flat[i]);
        results[i] = r;
        if (!ctl.out_dir.empty()) {
          std::string err;
          if (!store_case(ctl.out_dir, *flat[i], plan.experiments[flat[i]->experiment], plan.settings, r, err)) {
            const std::lock_guard<std::mutex> lock(err_mutex);
            std::fprintf(stderr, "windhover-campaign: %s\n", err.c_str());
            write_failed = true;
          }
        }
        ++done;
      }
    };
    const unsigned n_threads = static_cast<unsigned>(std::min<std::size_t>(ctl.jobs, std::max<std::size_t>(1, mine.size())));
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < n_threads; ++t) pool.emplace_back(worker);
    // Progress: a status line kept up to date on a terminal, else a line every 10 s (a log).
    constexpr int kLogEvery = 40;  // polls of 250 ms
    for (int poll = 1; done.load() < mine.size(); ++poll) {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      if (!ctl.tty && poll % kLogEvery != 0) continue;
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const std::size_t d = done.load();
      const double rate = el > 0 ? static_cast<double>(d) / el : 0.0;
      const double left = rate > 0 ? static_cast<double>(mine.size() - d) / rate : 0.0;
      std::fprintf(stderr, ctl.tty ? "\r%zu/%zu cases, %.1f cases/s, %.0f s left   "
                               : "windhover-campaign: %zu/%zu cases, %.1f cases/s, %.0f s left\n",
                   d + reused, mine.size() + reused, rate, left);
      std::fflush(stderr);
    }
    if (ctl.tty) std::fprintf(stderr, "\r\033[K");
    for (std::thread& t : pool) t.join();
    if (write_failed) return RunOutcome::kFailed;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (ctl.tty || ctl.stats) {
      double sim = 0.0;
      for (std::size_t i : mine) sim += results[i]->sim_s;
      std::fprintf(stderr,
                   "windhover-campaign: %zu cases flown, %zu reused, %u jobs: %.1f s wall, %.0f simulated s, %.0f "
                   "simulated s per wall s\n",
                   mine.size(), reused, n_threads, wall, sim, wall > 0 ? sim / wall : 0.0);
    }
    if (ctl.shard) {
      std::fprintf(stderr, "windhover-campaign: shard %zu/%zu done (%zu cases in %s); combine the shards with --merge\n",
                   ctl.shard->k, ctl.shard->n, mine.size() + reused, ctl.out_dir.c_str());
      return RunOutcome::kShardDone;
    }
  }

  return RunOutcome::kComplete;
}

Summary summarize_campaign(const CampaignPlan& plan, const std::vector<std::optional<CaseResult>>& results) {
  Summary summary;
  std::size_t at = 0;
  for (std::size_t e = 0; e < plan.experiments.size(); ++e) {
    std::vector<CaseResult> rs;
    for (std::size_t c = 0; c < plan.cases[e].size(); ++c) rs.push_back(*results[at++]);
    summary.experiments.push_back({plan.experiments[e], campaign_rows(plan.experiments[e], plan.cases[e], rs), plan.cases[e]});
  }
  return summary;
}

}  // namespace windhover::tools
