#include "tools/lib/campaign/campaign.hpp"
#include "tools/lib/io/input_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <span>
#include <sstream>

#include "tools/lib/cli/sensor_gate.hpp"
#include "tools/lib/runner/summary.hpp"
#include "tools/lib/scenario/scenario_file.hpp"

#ifndef WINDHOVER_SOURCE_DIR
#define WINDHOVER_SOURCE_DIR "."
#endif

namespace windhover::tools {

namespace {

std::string read_text(const std::string& path) {
  std::string text;
  std::string error;
  if (!read_input_file(path, InputKind::kScenario, text, error)) throw ScenarioFileError(error);
  return text;
}

/// FNV-1a, 64 bit, as 16 hex digits: identifies a file's content in case results.
std::string fnv1a_hex(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

Experiment experiment_from_file(const ScenarioFile& f, const std::string& text) {
  if (const std::string why = sensor_profile_refusal(f.scenario.sensors.profile); !why.empty()) {
    throw ScenarioFileError(f.path + ": [sensors] " + why);
  }
  Experiment e;
  e.name = f.name;
  e.base = f.scenario;
  e.payload = f.scenario.payload;
  e.wind = f.scenario.wind;
  e.paper = f.campaign.paper;
  e.mse_table = f.campaign.mse_table;
  e.max_table = f.campaign.max_table;
  // The [campaign] list of the paper's trajectories, or the file's own (e.g. a user path).
  e.trajectories = f.campaign.trajectories.empty() ? std::vector<trajectory::Path>{f.scenario.trajectory}
                                                   : f.campaign.trajectories;
  e.estimators = f.campaign.estimators;
  e.seeds = f.campaign.seeds;
  e.source = f.path;
  e.fingerprint = fnv1a_hex(text);
  return e;
}

Experiment load_experiment(const std::string& path) {
  const std::string text = read_text(path);
  return experiment_from_file(parse_scenario_text(text, path), text);
}

std::string paper_scenario_dir() {
  if (const char* env = std::getenv("WINDHOVER_SCENARIOS"); env != nullptr && *env != '\0') {
    return std::string(env) + "/paper";
  }
  return std::string(WINDHOVER_SOURCE_DIR) + "/tools/scenarios/paper";
}

const std::vector<Experiment>& paper_experiments() {
  static const std::vector<Experiment> kAll = [] {
    std::vector<std::string> files;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(paper_scenario_dir(), ec)) {
      if (entry.path().extension() == ".toml") files.push_back(entry.path().string());
    }
    if (ec || files.empty()) {
      throw ScenarioFileError(paper_scenario_dir() + ": no scenario files (set WINDHOVER_SCENARIOS to the "
                                                     "repository's tools/scenarios)");
    }
    std::sort(files.begin(), files.end());
    std::vector<Experiment> all;
    for (const std::string& f : files) all.push_back(load_experiment(f));
    return all;
  }();
  return kAll;
}

std::optional<Experiment> experiment_from_name(std::string_view name) {
  for (const Experiment& e : paper_experiments()) {
    if (e.name == name) return e;
  }
  return std::nullopt;
}

Cells cells(const Metrics& m) {
  return {m.mse_x, m.mse_y, m.mse_z, m.mse_t, m.max_x, m.max_y, m.max_z, m.max_t};
}

std::optional<Cells> paper_cells(const Experiment& e, estimation::Mode est, trajectory::Kind k) {
  const std::array<paper::Row, 6>* table = nullptr;
  if (e.paper == "payload-step" && est == estimation::Mode::kNominal) table = &paper::kPidPayloadStep;
  if (e.paper == "payload-step" && est == estimation::Mode::kNeuro) table = &paper::kNeuroPayloadStep;
  if (e.paper == "wind-step" && est == estimation::Mode::kNominal) table = &paper::kPidWindStep;
  if (e.paper == "wind-step" && est == estimation::Mode::kNeuro) table = &paper::kNeuroWindStep;
  if (table == nullptr) return std::nullopt;
  const paper::Row* r = paper::find_row(*table, k);
  if (r == nullptr) return std::nullopt;
  return Cells{r->mse[0], r->mse[1], r->mse[2], r->mse[3], r->max[0], r->max[1], r->max[2], r->max[3]};
}

namespace {

/// Counts non-finite rotor commands the flight task computed.
class CommandWatch final : public RunObserver {
 public:
  void on_tick(const TickRecord& r) override {
    if (r.fc == nullptr) return;
    for (double w : r.fc->omega_radps) {
      if (!std::isfinite(w)) ++non_finite;
    }
  }
  std::uint64_t non_finite = 0;
};

std::string safe(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.')) c = '_';
  }
  return out;
}

}  // namespace

CellStats cell_stats(const std::vector<Cells>& per_seed) {
  CellStats st;
  st.min.fill(INFINITY);
  st.max.fill(-INFINITY);
  for (const Cells& c : per_seed) {
    for (std::size_t i = 0; i < c.size(); ++i) {
      st.min[i] = std::fmin(st.min[i], c[i]);
      st.max[i] = std::fmax(st.max[i], c[i]);
    }
  }
  st.runs = per_seed.size();
  const double n = static_cast<double>(st.runs);
  for (std::size_t i = 0; i < st.mean.size(); ++i) {
    double sum = 0.0;
    for (const Cells& c : per_seed) sum += c[i];
    st.mean[i] = sum / n;
    double ss = 0.0;
    for (const Cells& c : per_seed) ss += (c[i] - st.mean[i]) * (c[i] - st.mean[i]);
    st.sd[i] = n > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
  }
  return st;
}

bool seed_matters(const Scenario& sc) {
  return sc.wind.profile != sitl::WindProfile::kNone || sc.sensor_noise.any() || sc.sensors.any() ||
         sc.estimator == estimation::Mode::kNeuro;
}

std::vector<CampaignCase> campaign_cases(const Experiment& e, std::size_t index, const CampaignConfig& cfg) {
  const std::vector<estimation::Mode>& estimators =
      (!cfg.override_grid && !e.estimators.empty()) ? e.estimators : cfg.estimators;
  std::vector<std::uint64_t> seeds = cfg.seeds;
  if (!cfg.override_grid && e.seeds > 0) {
    seeds.clear();
    for (unsigned s = 1; s <= e.seeds; ++s) seeds.push_back(s);
  }
  std::vector<CampaignCase> out;
  std::size_t row = 0;
  for (estimation::Mode est : estimators) {
    for (const trajectory::Path& path : e.trajectories) {
      Scenario sc = e.base;
      sc.trajectory = path;
      sc.payload = e.payload;
      sc.wind = e.wind;
      sc.estimator = est;
      if (cfg.duration_s) sc.duration_s = *cfg.duration_s;
      if (cfg.reversible_rotors) set_reversible_escs(sc, *cfg.reversible_rotors);
      if (cfg.mass_handover) sc.estimator_settings.mass_handover = *cfg.mass_handover;
      if (cfg.bootstrap) sc.estimator_settings.bootstrap = *cfg.bootstrap;
      if (cfg.sensors && *cfg.sensors != sc.sensors.profile) sc.sensors = sitl::sensor_profile_params(*cfg.sensors);
      if (cfg.plant_scale) sc.plant = sitl::scaled(sc.plant, *cfg.plant_scale);
      // A flight the seed does not change is flown once: the first seed only.
      std::span<const std::uint64_t> row_seeds(seeds);
      if (!cfg.all_seeds && !seed_matters(sc)) row_seeds = row_seeds.first(std::min<std::size_t>(1, seeds.size()));
      for (std::uint64_t seed : row_seeds) {
        CampaignCase c;
        c.experiment = index;
        c.row = row;
        c.trajectory = path;
        c.estimator = est;
        c.seed = seed;
        c.scenario = sc;
        c.scenario.seed = seed;
        c.id = safe(e.name) + "/" + safe(trajectory::name(path)) + "/" + safe(estimation::name(est)) + "/" +
               std::to_string(seed);
        out.push_back(std::move(c));
      }
      ++row;
    }
  }
  return out;
}

CaseResult run_case(const CampaignCase& c) {
  CommandWatch watch;
  const RunResult r = run_scenario(c.scenario, &watch);
  CaseResult out;
  out.cells = cells(r.metrics);
  out.non_finite_commands = watch.non_finite;
  out.estimator_resets = r.estimator_resets;
  if (c.scenario.estimator == estimation::Mode::kNeuro) {
    const estimation::BankCounters& b = r.estimators;
    const std::string why[3] = {untrained_reason(b.mass, b.mass_training),
                                untrained_reason(b.dist_x, b.dist_x_training),
                                untrained_reason(b.dist_y, b.dist_y_training)};
    const char* names[3] = {"mass", "dist_x", "dist_y"};
    for (int i = 0; i < 3; ++i) {
      if (!why[i].empty()) out.untrained.push_back(std::string(names[i]) + ": " + why[i]);
    }
  }
  out.sim_s = static_cast<double>(r.ticks > 0 ? r.ticks - 1 : 0) * control::kTs_s;
  return out;
}

std::vector<CampaignRow> campaign_rows(const Experiment& e, const std::vector<CampaignCase>& cases,
                                       const std::vector<CaseResult>& results) {
  std::vector<CampaignRow> rows;
  std::vector<std::vector<Cells>> per_seed;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const CampaignCase& c = cases[i];
    if (c.row >= rows.size()) {
      rows.resize(c.row + 1);
      per_seed.resize(c.row + 1);
      CampaignRow& row = rows[c.row];
      row.trajectory = c.trajectory;
      row.estimator = c.estimator;
      row.paper = paper_cells(e, c.estimator, c.trajectory.kind);
    }
    CampaignRow& row = rows[c.row];
    per_seed[c.row].push_back(results[i].cells);
    row.stats.non_finite_commands += results[i].non_finite_commands;
    row.stats.estimator_resets += results[i].estimator_resets;
    row.stats.untrained_networks += results[i].untrained.size();
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    CampaignRow& row = rows[r];
    const std::uint64_t non_finite = row.stats.non_finite_commands;
    const std::uint64_t resets = row.stats.estimator_resets;
    const std::uint64_t untrained = row.stats.untrained_networks;
    row.stats = cell_stats(per_seed[r]);
    row.stats.non_finite_commands = non_finite;
    row.stats.estimator_resets = resets;
    row.stats.untrained_networks = untrained;
  }
  return rows;
}

std::vector<CampaignRow> run_campaign(const Experiment& e, const CampaignConfig& cfg) {
  CampaignConfig c = cfg;
  c.override_grid = true;  // the caller's estimators and seeds
  const std::vector<CampaignCase> cases = campaign_cases(e, 0, c);
  std::vector<CaseResult> results;
  results.reserve(cases.size());
  for (const CampaignCase& k : cases) results.push_back(run_case(k));
  return campaign_rows(e, cases, results);
}

}  // namespace windhover::tools
