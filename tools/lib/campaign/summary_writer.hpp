// A campaign's summary: Markdown tables in the paper's layout (ours, the paper's value in
// brackets), CSV and JSON. Deterministic: no dates, no wall times, only what the flights gave.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <cstdio>
#include <string>
#include <vector>

#include "tools/lib/campaign/campaign.hpp"

namespace windhover::tools {

struct ExperimentSummary {
  Experiment experiment;
  std::vector<CampaignRow> rows;
  std::vector<CampaignCase> cases;
};

struct Summary {
  std::vector<ExperimentSummary> experiments;
};

std::string summary_markdown(const Summary& s);
/// {"esc", "duration_s", "experiments": [{name, payload, wind, seeds, rows: [...]}]}
nlohmann::json summary_json(const Summary& s);
/// summary_json on one line of out (windhover-campaign --json).
void print_summary_json(std::FILE* out, const Summary& s);
/// experiment,trajectory,estimator,runs,statistic,mse_x,...,max_t (statistic: mean, sd, min, max, paper)
std::string summary_csv(const Summary& s);
/// DIR/summary.md, DIR/summary.csv, DIR/summary.json.
bool write_summary_files(const std::string& dir, const Summary& s, std::string& err);

}  // namespace windhover::tools
