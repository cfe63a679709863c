#include "tools/lib/campaign/summary_writer.hpp"

#include <nlohmann/json.hpp>
#include "tools/lib/io/output_file.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

namespace windhover::tools {

namespace {

std::string esc_name(const Scenario& sc) { return sc.vehicle.reversible_rotors ? "reversible" : "forward-only"; }

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::vector<std::uint64_t> seeds_of(const ExperimentSummary& e) {
  std::set<std::uint64_t> s;
  for (const CampaignCase& c : e.cases) s.insert(c.seed);
  return {s.begin(), s.end()};
}

const Scenario& first_scenario(const ExperimentSummary& e) {
  static const Scenario kDefault{};
  return e.cases.empty() ? kDefault : e.cases.front().scenario;
}

}  // namespace

std::string summary_markdown(const Summary& s) {
  std::string out;
  if (!s.experiments.empty()) {
    const Scenario& sc = first_scenario(s.experiments.front());
    out += "# windhover-campaign: " + esc_name(sc) + " ESCs, " + fmt("%.0f", sc.duration_s) + " s flights\n";
  }
  for (const ExperimentSummary& es : s.experiments) {
    const Experiment& e = es.experiment;
    const Scenario& sc = first_scenario(es);
    const std::size_t n_seeds = seeds_of(es).size();
    for (int table = 0; table < 2; ++table) {
      const char* what = table == 0 ? "MSE" : "MAX";
      const std::string& paper_table = table == 0 ? e.mse_table : e.max_table;
      out += "\n### " + e.name + ", " + what + " of the tracking error";
      if (!paper_table.empty()) out += " (paper: " + paper_table + ")";
      out += "\n\n" + esc_name(sc) + " ESCs, " + fmt("%.0f", sc.duration_s) + " s; ";
      out += "mean ± sample standard deviation over the seeds (" + std::to_string(n_seeds) +
             "; one flight where the seed changes nothing: no wind and no network); the paper's value in "
             "brackets.\n\n";
      out += std::string("| trajectory | estimator | ") + what + "_x | " + what + "_y | " + what + "_z | " + what +
             "_T |\n";
      out += "|---|---|---:|---:|---:|---:|\n";
      for (const CampaignRow& r : es.rows) {
        out += "| " + std::string(trajectory::name(r.trajectory)) + " | " + std::string(estimation::name(r.estimator)) +
               " |";
        for (std::size_t c = 0; c < 4; ++c) {
          const std::size_t i = static_cast<std::size_t>(table) * 4 + c;
          out += fmt(" %.4f", r.stats.mean[i]);
          if (r.stats.runs > 1) out += fmt(" ± %.4f", r.stats.sd[i]);
          if (r.paper) out += fmt(" (%.4f)", (*r.paper)[i]);
          out += " |";
        }
        out += "\n";
      }
    }
  }
  return out;
}

nlohmann::json summary_json(const Summary& s) {
  nlohmann::json out;
  if (!s.experiments.empty()) {
    const Scenario& sc = first_scenario(s.experiments.front());
    out["esc"] = esc_name(sc);
    out["duration_s"] = sc.duration_s;
  }
  out["experiments"] = nlohmann::json::array();
  for (const ExperimentSummary& es : s.experiments) {
    const Experiment& e = es.experiment;
    nlohmann::json j;
    j["name"] = e.name;
    j["payload"] = std::string(sitl::name(e.payload));
    j["wind"] = std::string(sitl::name(e.wind));
    j["esc"] = esc_name(first_scenario(es));
    j["duration_s"] = first_scenario(es).duration_s;
    j["seeds"] = seeds_of(es);
    j["cases"] = es.cases.size();
    if (!e.source.empty()) j["scenario_file"] = std::filesystem::path(e.source).filename().string();
    j["rows"] = nlohmann::json::array();
    for (const CampaignRow& r : es.rows) {
      nlohmann::json row;
      row["trajectory"] = std::string(trajectory::name(r.trajectory));
      row["estimator"] = std::string(estimation::name(r.estimator));
      row["runs"] = r.stats.runs;
      row["non_finite_commands"] = r.stats.non_finite_commands;
      row["estimator_resets"] = r.stats.estimator_resets;
      row["untrained_networks"] = r.stats.untrained_networks;  // summed over the row's runs
      for (std::size_t i = 0; i < kMetricKeys.size(); ++i) {
        row["mean"][kMetricKeys[i]] = r.stats.mean[i];
        row["sd"][kMetricKeys[i]] = r.stats.sd[i];
        row["min"][kMetricKeys[i]] = r.stats.min[i];
        row["max"][kMetricKeys[i]] = r.stats.max[i];
        if (r.paper) row["paper"][kMetricKeys[i]] = (*r.paper)[i];
      }
      j["rows"].push_back(row);
    }
    out["experiments"].push_back(j);
  }
  return out;
}

std::string summary_csv(const Summary& s) {
  std::string out = "experiment,trajectory,estimator,runs,statistic";
  for (const char* k : kMetricKeys) out += std::string(",") + k;
  out += "\n";
  for (const ExperimentSummary& es : s.experiments) {
    for (const CampaignRow& r : es.rows) {
      const std::string head = es.experiment.name + "," + std::string(trajectory::name(r.trajectory)) + "," +
                               std::string(estimation::name(r.estimator)) + "," + std::to_string(r.stats.runs) + ",";
      auto line = [&](const char* stat, const Cells& c) {
        out += head + stat;
        for (double v : c) out += fmt(",%.17g", v);
        out += "\n";
      };
      line("mean", r.stats.mean);
      line("sd", r.stats.sd);
      line("min", r.stats.min);
      line("max", r.stats.max);
      if (r.paper) line("paper", *r.paper);
    }
  }
  return out;
}

bool write_summary_files(const std::string& dir, const Summary& s, std::string& err) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::pair<const char*, std::string> files[] = {
      {"summary.md", summary_markdown(s)}, {"summary.csv", summary_csv(s)}, {"summary.json", summary_json(s).dump(1) + "\n"}};
  for (const auto& [name, text] : files) {
    const std::string path = (std::filesystem::path(dir) / name).string();
    const std::string partial = partial_name(path);  // renamed when complete
    std::ofstream out(partial, std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      discard_file(partial, path);
      err = path + ": cannot write";
      return false;
    }
    if (!publish_file(partial, path, err)) return false;
  }
  return true;
}

void print_summary_json(std::FILE* out, const Summary& s) {
  std::fprintf(out, "%s\n", summary_json(s).dump().c_str());
}

}  // namespace windhover::tools
