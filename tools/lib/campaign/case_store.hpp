// One result file per campaign case (DIR/cases/<id>.json): what makes a campaign resumable
// and its shards mergeable. A file counts only if it names the same case, the same scenario
// file content and the same overrides; it is written to a temporary name and renamed, so an
// interrupted campaign leaves only whole files.
#pragma once

#include <optional>
#include <string>

#include "tools/lib/campaign/campaign.hpp"

namespace windhover::tools {

/// The campaign-wide overrides that change a case's flight.
struct RunSettings {
  std::optional<double> duration_s;
  std::optional<bool> reversible_rotors;
  bool all_seeds = false;
  std::optional<sitl::AirframeScale> plant_scale;  ///< --plant-*-scale (none: the files' plants)
  std::optional<bool> mass_handover;               ///< --mass-handover (none: the files')
  std::optional<sitl::SensorProfile> sensors;      ///< --sensors (none: the files')
  std::optional<estimation::Bootstrap> bootstrap;  ///< --bootstrap (none: the files')
};

/// DIR/cases/<id with '/' as '__'>.json
std::string case_path(const std::string& dir, const CampaignCase& c);
/// The case's result if DIR holds a matching file.
std::optional<CaseResult> load_case(const std::string& dir, const CampaignCase& c, const Experiment& e,
                                    const RunSettings& s);
/// Writes the case's file; false (and err) on an I/O error.
bool store_case(const std::string& dir, const CampaignCase& c, const Experiment& e, const RunSettings& s,
                const CaseResult& r, std::string& err);

}  // namespace windhover::tools
