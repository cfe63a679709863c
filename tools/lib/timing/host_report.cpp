#include "tools/lib/timing/host_report.hpp"
#include "tools/lib/io/output_file.hpp"

#include <nlohmann/json.hpp>

#include "hal/stage_probe.hpp"

namespace windhover::tools::wcet {

namespace {

nlohmann::json summary_json(const Summary& s, const char* suffix) {
  nlohmann::json j;
  j[std::string("min") + suffix] = s.min;
  j[std::string("median") + suffix] = s.median;
  j[std::string("p99") + suffix] = s.p99;
  j[std::string("p999") + suffix] = s.p999;
  j[std::string("max") + suffix] = s.max;
  return j;
}

}  // namespace

nlohmann::json host_timing_json(const CostTable& table) {
  const Summary all = summarize(table.tick);
  nlohmann::json j;
  j["target"] = "host";
  j["ticks"] = all.n;
  j["min_us"] = all.min;
  j["median_us"] = all.median;
  j["p99_us"] = all.p99;
  j["p999_us"] = all.p999;
  j["max_us"] = all.max;
  j["worst_tick"] = table.worst_tick;
  j["worst_phase"] = table.worst_phase;
  nlohmann::json stages = nlohmann::json::object();
  for (std::size_t i = 0; i < hal::kStageCount; ++i) {
    const Summary s = summarize(table.stage[i]);
    nlohmann::json js = summary_json(s, "_us");
    js["ticks"] = s.n;
    js["in_worst_tick_us"] = table.worst_stages[i];
    stages[std::string(hal::kStageNames[i])] = js;
  }
  j["stages"] = stages;
  const Summary lat = summarize(table.latency);
  nlohmann::json jl = summary_json(lat, "_us");
  jl["worst_tick"] = table.worst_latency_tick;
  j["command_latency"] = jl;
  return j;
}

void print_host_timing(std::FILE* out, const CostTable& table, const Stream& stream, bool cold,
                       const std::vector<std::string>& realtime_lines, const std::string& pacer) {
  const Summary all = summarize(table.tick);
  std::fprintf(out, "windhover-wcet --target host: %llu ticks of %zu episodes (sensors %s)%s\n",
              static_cast<unsigned long long>(all.n), stream.episodes.size(),
              std::string(sitl::name(stream.sensors)).c_str(), cold ? " (cold cache)" : "");
  for (const std::string& line : realtime_lines) std::fprintf(out, "  %s\n", line.c_str());
  std::fprintf(out, "  %s\n", pacer.c_str());
  std::fprintf(out, "replay: every rotor command equals the recording's\n");
  std::fprintf(out, "tick [us]: min %.2f  median %.2f  p99 %.2f  p99.9 %.2f  max %.2f\n", all.min, all.median,
              all.p99, all.p999, all.max);
  std::fprintf(out, "worst tick %llu: %s\n", static_cast<unsigned long long>(table.worst_tick), table.worst_phase.c_str());
  const Summary lat = summarize(table.latency);
  std::fprintf(out, "command latency [us] (the tick up to the rotor command and NodeStatus; learning runs after it): "
              "median %.2f  p99.9 %.2f  max %.2f (tick %llu)\n",
              lat.median, lat.p999, lat.max, static_cast<unsigned long long>(table.worst_latency_tick));
  std::fprintf(out, "\n%-18s %8s %9s %9s %9s %9s %12s\n", "stage [us]", "ticks", "median", "p99", "p99.9", "max",
              "worst tick");
  for (std::size_t i = 0; i < hal::kStageCount; ++i) {
    const Summary s = summarize(table.stage[i]);
    std::fprintf(out, "%-18s %8llu %9.2f %9.2f %9.2f %9.2f %12.2f\n", std::string(hal::kStageNames[i]).c_str(),
                static_cast<unsigned long long>(s.n), s.median, s.p99, s.p999, s.max, table.worst_stages[i]);
  }
  std::fprintf(out, "\n%-28s %8s %9s %9s %9s %10s\n", "phase [us]", "ticks", "median", "p99.9", "max", "worst at");
  for (std::size_t c = 0; c < kPhaseCategoryCount; ++c) {
    const Summary s = summarize(table.by_phase[c]);
    std::fprintf(out, "%-28s %8llu %9.2f %9.2f %9.2f %10llu\n",
                std::string(name(static_cast<PhaseCategory>(c))).c_str(),
                static_cast<unsigned long long>(s.n), s.median, s.p999, s.max,
                static_cast<unsigned long long>(table.worst_in_phase[c]));
  }
  std::fprintf(out, "\nhistogram of the tick time:\n");
  for (const std::string& line : histogram(table.tick, "us")) std::fprintf(out, "%s\n", line.c_str());
}

bool write_histogram_csv(const std::string& path, const CostTable& table, const std::vector<std::string>& phases) {
  // Under a partial name, renamed when complete (output_file.hpp).
  const std::string partial = partial_name(path);
  std::FILE* f = std::fopen(partial.c_str(), "w");
  if (f == nullptr) {
    return false;
  }
  std::fprintf(f, "tick,us,phase\n");
  for (std::size_t i = 0; i < table.tick.size(); ++i) {
    std::fprintf(f, "%llu,%.3f,\"%s\"\n", static_cast<unsigned long long>(table.tick_index[i]), table.tick[i],
                 phases[i].c_str());
  }
  const bool written = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !written) {
    discard_file(partial, path);
    return false;
  }
  std::string error;
  return publish_file(partial, path, error);
}

void print_host_timing_json(std::FILE* out, const CostTable& table) {
  std::fprintf(out, "%s\n", host_timing_json(table).dump().c_str());
}

void print_target_json(std::FILE* out, const CostTable& table, const Summary& all, const Summary& lat,
                       std::string_view sensors) {
  nlohmann::json j;
  j["target"] = "cortex-m7";
  j["sensors"] = std::string(sensors);
  j["ticks"] = all.n;
  j["median_instructions"] = all.median;
  j["max_instructions"] = all.max;
  j["worst_tick"] = table.worst_tick;
  j["worst_phase"] = table.worst_phase;
  nlohmann::json stages = nlohmann::json::object();
  for (std::size_t i = 0; i < hal::kStageCount; ++i) {
    const Summary s = summarize(table.stage[i]);
    stages[std::string(hal::kStageNames[i])] = {{"ticks", s.n},
                                                {"median_instructions", s.median},
                                                {"p99_instructions", s.p99},
                                                {"max_instructions", s.max},
                                                {"in_worst_tick_instructions", table.worst_stages[i]}};
  }
  j["stages"] = stages;
  nlohmann::json phases = nlohmann::json::object();
  for (std::size_t c = 0; c < kPhaseCategoryCount; ++c) {
    const Summary s = summarize(table.by_phase[c]);
    phases[std::string(name(static_cast<PhaseCategory>(c)))] = {
        {"ticks", s.n}, {"median_instructions", s.median}, {"max_instructions", s.max},
        {"worst_tick", table.worst_in_phase[c]}};
  }
  j["phases"] = phases;
  j["estimate_us_at_480mhz"] = {{"cpi_1", all.max / 480.0}, {"cpi_2", 2.0 * all.max / 480.0}};
  j["command_latency"] = {{"median_instructions", lat.median},
                          {"p99_instructions", lat.p99},
                          {"max_instructions", lat.max},
                          {"worst_tick", table.worst_latency_tick}};
  std::fprintf(out, "%s\n", j.dump().c_str());
}

}  // namespace windhover::tools::wcet
