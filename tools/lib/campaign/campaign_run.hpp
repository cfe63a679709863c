// Running a campaign: its cases laid out in order, each case's result taken from a case file
// (an interrupted campaign resumes; --merge combines the shards' files) or flown on a pool of
// threads with a progress line, and the summary made from the results in case order (the same
// arithmetic whatever the source of each result).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tools/lib/campaign/campaign.hpp"
#include "tools/lib/campaign/case_store.hpp"
#include "tools/lib/campaign/summary_writer.hpp"

namespace windhover::tools {

/// One slice of a campaign's cases: case i belongs to slice i mod n + 1.
struct Shard {
  std::size_t k = 1;  ///< 1-based
  std::size_t n = 1;
};

/// "K/N" with 1 <= K <= N, else nothing.
std::optional<Shard> parse_shard(const std::string& s);

/// The experiments' cases, per experiment and in one flat list (pointers into cases).
struct CampaignPlan {
  std::vector<Experiment> experiments;
  std::vector<std::vector<CampaignCase>> cases;
  std::vector<const CampaignCase*> flat;
  RunSettings settings;
};

/// cfg.override_grid is set from override_grid: flags given on the command line win over the
/// files' [campaign] grid.
CampaignPlan plan_campaign(std::vector<Experiment> experiments, const CampaignConfig& cfg, bool override_grid);

struct RunControl {
  unsigned jobs = 1;
  std::string out_dir;                  ///< case files and summary; empty: none
  std::optional<Shard> shard;           ///< fly this slice only (needs out_dir)
  std::vector<std::string> merge_dirs;  ///< take every result from these directories' case files
  bool stats = false;                   ///< print the wall and simulated time (always on a terminal)
  bool tty = false;                     ///< stderr is a terminal: a live progress line
};

enum class RunOutcome {
  kComplete,   ///< every result is there: make the summary
  kShardDone,  ///< this slice's case files are written; --merge makes the summary
  kFailed,     ///< said on stderr (missing merge results, an unwritable --out)
};

/// Fills results (in plan.flat's order) from case files or flights.
RunOutcome collect_results(const CampaignPlan& plan, const RunControl& ctl,
                           std::vector<std::optional<CaseResult>>& results);

/// The summary of complete results.
Summary summarize_campaign(const CampaignPlan& plan, const std::vector<std::optional<CaseResult>>& results);

}  // namespace windhover::tools
