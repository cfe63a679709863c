// The experiment campaign behind Tables 3-6: one disturbance, the six trajectories, each
// estimator, over a set of seeds; per cell the mean and the spread (sample standard
// deviation) over the seeds. The paper's experiments are scenario files
// (tools/scenarios/paper/*.toml); used by windhover-campaign and the functional tests.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tools/lib/campaign/paper_tables.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"

namespace windhover::tools {

struct ScenarioFile;

/// One experiment: a scenario flown over trajectories x estimators x seeds.
struct Experiment {
  std::string name;                 ///< e.g. "payload-step"
  sitl::PayloadParams payload = sitl::PayloadProfile::kNone;
  sitl::WindParams wind = sitl::WindProfile::kNone;
  std::string mse_table;            ///< "Table 3" where the paper has one
  std::string max_table;
  std::string paper;                ///< the paper's values beside: "payload-step", "wind-step" or ""
  Scenario base{};                  ///< everything else the scenario file says (vehicle, gains, ...)
  std::vector<trajectory::Path> trajectories{trajectory::kAllKinds.begin(), trajectory::kAllKinds.end()};
  std::vector<estimation::Mode> estimators;  ///< empty: CampaignConfig::estimators
  unsigned seeds = 0;                        ///< 0: CampaignConfig::seeds
  std::string source;                        ///< the scenario file ("" when built in code)
  std::string fingerprint;                   ///< changes when the file's content changes
};

/// An experiment from a scenario file (its [campaign] table gives the grid).
Experiment experiment_from_file(const ScenarioFile& file, const std::string& file_text);

/// Where the paper's scenario files are: $WINDHOVER_SCENARIOS/paper if set, else the source
/// tree's tools/scenarios/paper.
std::string paper_scenario_dir();
/// The paper's experiments, read from paper_scenario_dir() in file-name order: undisturbed,
/// payload-step (Tables 3, 4), payload-sine (35), wind-step (Tables 5, 6), wind-sine (44).
/// Throws ScenarioFileError when a file is bad.
const std::vector<Experiment>& paper_experiments();
std::optional<Experiment> experiment_from_name(std::string_view name);
/// Reads one scenario file as an experiment (throws ScenarioFileError).
Experiment load_experiment(const std::string& path);

inline constexpr std::array<const char*, 8> kMetricKeys = {"mse_x", "mse_y", "mse_z", "mse_t",
                                                           "max_x", "max_y", "max_z", "max_t"};
using Cells = std::array<double, 8>;
Cells cells(const Metrics& m);

struct CellStats {
  Cells mean{};
  Cells sd{};   ///< sample standard deviation over seeds (0 for one seed)
  Cells min{};
  Cells max{};
  std::uint64_t runs = 0;
  std::uint64_t non_finite_commands = 0;  ///< over all runs (must be 0)
  std::uint64_t estimator_resets = 0;
  std::uint64_t untrained_networks = 0;  ///< neural networks that never trained, over all runs
};

struct CampaignRow {
  trajectory::Path trajectory{};
  estimation::Mode estimator{};
  CellStats stats{};
  std::optional<Cells> paper{};  ///< the paper's value for this row, if it publishes one
};

struct CampaignConfig {
  std::vector<estimation::Mode> estimators{estimation::Mode::kNominal, estimation::Mode::kNeuro,
                                           estimation::Mode::kDob, estimation::Mode::kRls,
                                           estimation::Mode::kOracle};
  std::vector<std::uint64_t> seeds{1};
  std::optional<double> duration_s;      ///< overrides the scenario's (15 s in the paper's)
  std::optional<bool> reversible_rotors; ///< overrides the scenario's ESC model
  std::optional<bool> mass_handover;     ///< overrides the scenario's hand-over setting
  std::optional<estimation::Bootstrap> bootstrap;  ///< overrides the scenario's bootstrap (neuro)
  std::optional<sitl::SensorProfile> sensors;  ///< overrides the scenario's sensor profile
  bool all_seeds = false;  ///< fly every seed even where it changes nothing
  /// Applies to the experiment's own grid: when false, the experiment's [campaign] estimators
  /// and seeds win over the two above.
  bool override_grid = false;
  /// The true plant against the firmware's belief: factors on each scenario's plant.
  std::optional<sitl::AirframeScale> plant_scale;
};

/// The statistics of a cell over its seeds: mean, sample standard deviation (0 for one
/// seed), min and max of each metric; runs = the number of seeds.
CellStats cell_stats(const std::vector<Cells>& per_seed);

/// The paper's row for (experiment, estimator, trajectory), or nothing.
std::optional<Cells> paper_cells(const Experiment& e, estimation::Mode est, trajectory::Kind k);

/// One flight of a campaign.
struct CampaignCase {
  std::size_t experiment = 0;  ///< index into the campaign's experiments
  std::size_t row = 0;         ///< index of its row in the experiment (estimator-major)
  trajectory::Path trajectory{};
  estimation::Mode estimator{};
  std::uint64_t seed = 1;
  Scenario scenario{};
  std::string id;              ///< "EXPERIMENT/TRAJECTORY/ESTIMATOR/SEED", unique, file-name safe
};

struct CaseResult {
  Cells cells{};
  std::uint64_t non_finite_commands = 0;
  std::uint64_t estimator_resets = 0;
  /// Neuro: "mass: too few samples (12 of 20)" for each network that never trained.
  std::vector<std::string> untrained;
  double sim_s = 0.0;
};

/// Does the seed change this flight? (wind, sensor noise or the networks' initial weights)
bool seed_matters(const Scenario& sc);
/// The experiment's cases in a fixed order: estimators, then trajectories, then seeds. Seeds
/// that change nothing are flown once unless cfg.all_seeds.
std::vector<CampaignCase> campaign_cases(const Experiment& e, std::size_t index, const CampaignConfig& cfg);
/// Flies one case.
CaseResult run_case(const CampaignCase& c);
/// The rows of an experiment from its cases' results (results[i] belongs to cases[i]).
std::vector<CampaignRow> campaign_rows(const Experiment& e, const std::vector<CampaignCase>& cases,
                                       const std::vector<CaseResult>& results);

/// Flies every trajectory x estimator x seed of the experiment. The seed drives the wind noise
/// and the networks' initial weights, so without wind nominal and oracle rows are flown once
/// (every seed gives the same flight).
std::vector<CampaignRow> run_campaign(const Experiment& e, const CampaignConfig& cfg);

}  // namespace windhover::tools
