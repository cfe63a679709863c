#include "tools/lib/campaign/case_store.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace windhover::tools {

namespace {

std::string settings_key(const Experiment& e, const RunSettings& s) {
  std::ostringstream k;
  k.precision(17);
  k << e.fingerprint << ";duration=" << (s.duration_s ? *s.duration_s : -1.0)
    << ";esc=" << (s.reversible_rotors ? (*s.reversible_rotors ? "reversible" : "forward-only") : "file");
  // Only a scaled plant changes the key, so case files written before the plant scales resume.
  if (s.plant_scale) {
    const sitl::AirframeScale& p = *s.plant_scale;
    k << ";plant=" << p.mass << "," << p.inertia << "," << p.thrust << "," << p.drag << "," << p.arm;
  }
  if (s.mass_handover) k << ";handover=" << (*s.mass_handover ? "on" : "off");
  if (s.sensors) k << ";sensors=" << sitl::name(*s.sensors);
  if (s.bootstrap) k << ";bootstrap=" << estimation::name(*s.bootstrap);
  // The defaults a file that names neither flies with (issue 23 changed both): a case file
  // flown under other defaults is flown again, not taken.
  const EstimatorSettings d{};
  k << ";defaults=handover:" << (d.mass_handover ? "on" : "off") << ",bootstrap:" << estimation::name(d.bootstrap);
  return k.str();
}

}  // namespace

std::string case_path(const std::string& dir, const CampaignCase& c) {
  std::string name = c.id;
  for (std::size_t p = name.find('/'); p != std::string::npos; p = name.find('/')) name.replace(p, 1, "__");
  return (std::filesystem::path(dir) / "cases" / (name + ".json")).string();
}

std::optional<CaseResult> load_case(const std::string& dir, const CampaignCase& c, const Experiment& e,
                                    const RunSettings& s) {
  std::ifstream in(case_path(dir, c));
  if (!in) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || j.value("case", "") != c.id || j.value("settings", "") != settings_key(e, s)) {
    return std::nullopt;
  }
  try {
    CaseResult r;
    for (std::size_t i = 0; i < kMetricKeys.size(); ++i) r.cells[i] = j.at("metrics").at(kMetricKeys[i]).get<double>();
    r.non_finite_commands = j.at("non_finite_commands").get<std::uint64_t>();
    r.estimator_resets = j.at("estimator_resets").get<std::uint64_t>();
    r.untrained = j.at("untrained_networks").get<std::vector<std::string>>();
    r.sim_s = j.at("sim_s").get<double>();
    return r;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;  // not a whole result: fly the case again
  }
}

bool store_case(const std::string& dir, const CampaignCase& c, const Experiment& e, const RunSettings& s,
                const CaseResult& r, std::string& err) {
  nlohmann::json j;
  j["case"] = c.id;
  j["settings"] = settings_key(e, s);
  j["experiment"] = e.name;
  j["trajectory"] = std::string(trajectory::name(c.trajectory));
  j["estimator"] = std::string(estimation::name(c.estimator));
  j["seed"] = c.seed;
  for (std::size_t i = 0; i < kMetricKeys.size(); ++i) j["metrics"][kMetricKeys[i]] = r.cells[i];
  j["non_finite_commands"] = r.non_finite_commands;
  j["estimator_resets"] = r.estimator_resets;
  j["untrained_networks"] = r.untrained;  // neuro: each network that never trained, and why
  j["sim_s"] = r.sim_s;
  const std::string path = case_path(dir, c);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << j.dump() << "\n";
    out.close();
    if (!out) {
      err = tmp + ": cannot write the case result";
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    err = path + ": " + ec.message();
    return false;
  }
  return true;
}

}  // namespace windhover::tools
