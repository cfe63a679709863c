// windhover-wcet: times the flight task (the firmware library as flown) tick by tick and stage
// by stage over a recorded sensor stream that drives every phase of the estimators, on the
// host (monotonic clock) or on the Cortex-M7 image in QEMU (instruction counts).
#include <nlohmann/json.hpp>

#include <valgrind/callgrind.h>

#include <cstdio>
#include <string>

#include "tools/wcet/options.hpp"
#include "tools/wcet/host_timing.hpp"
#include "tools/wcet/replay.hpp"
#include "tools/wcet/stream.hpp"
#include "tools/wcet/target.hpp"

namespace wt = windhover::tools;
namespace ww = windhover::tools::wcet;
namespace hal = windhover::hal;

namespace {

/// Under callgrind: one dump per stage of one tick (the dumps' totals are its instructions).
class CallgrindProbe final : public ww::CountingProbe {
 public:
  void begin_tick() noexcept override {
    CountingProbe::begin_tick();
    CALLGRIND_ZERO_STATS;
    CALLGRIND_TOGGLE_COLLECT;
    current_ = -1;
  }
  void enter(hal::Stage s) noexcept override {
    dump();
    current_ = static_cast<int>(s);
    CountingProbe::enter(s);
  }
  void end_tick() noexcept override {
    dump();
    CALLGRIND_TOGGLE_COLLECT;
  }

 private:
  void dump() noexcept {
    if (current_ < 0) {
      CALLGRIND_ZERO_STATS;
      return;
    }
    const std::string tag = "stage:" + std::string(hal::name(static_cast<hal::Stage>(current_)));
    CALLGRIND_DUMP_STATS_AT(tag.c_str());
  }
  int current_ = -1;
};

nlohmann::json summary_json(const ww::Summary& s, const char* suffix) {
  nlohmann::json j;
  j[std::string("min") + suffix] = s.min;
  j[std::string("median") + suffix] = s.median;
  j[std::string("p99") + suffix] = s.p99;
  j[std::string("p999") + suffix] = s.p999;
  j[std::string("max") + suffix] = s.max;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  ww::WcetOptions o;
  if (const wt::CliParse p = ww::parse_wcet_options(argc, argv, o); !p.run) return wt::finish(p);
  const std::string& target = o.target;
  const bool json = o.json;
  const bool cold = o.cold;
  const std::size_t evict_mib = o.evict_mib;
  const int rt_priority = o.rt_priority;
  int cpu = o.cpu;
  const std::string& histogram_path = o.histogram_path;
  const std::string& stream_out = o.stream_out;
  const long long callgrind_tick = o.callgrind_tick;
  const ww::TargetOptions& topt = o.topt;
  ww::StreamConfig scfg;
  scfg.scenario = o.scenario;
  scfg.schedule = o.sched;
  scfg.min_ticks = o.ticks != 0 ? o.ticks : (target == "cortex-m7" ? 4500 : 100'000);
  scfg.cycle = o.cycle;

  const ww::Stream stream = ww::record_stream(scfg);
  if (!stream_out.empty()) {
    std::string error;
    if (!ww::write_stream_file(stream, stream_out, error)) {
      std::fprintf(stderr, "windhover-wcet: --stream-out: %s\n", error.c_str());
      return 2;
    }
  }

  if (callgrind_tick >= 0) {
    const auto k = static_cast<std::uint64_t>(callgrind_tick);
    if (k >= stream.ticks.size()) {
      std::fprintf(stderr, "windhover-wcet: --callgrind-tick %llu: the stream has %zu ticks\n",
                   static_cast<unsigned long long>(k), stream.ticks.size());
      return 2;
    }
    CallgrindProbe probe;
    ww::ReplayOptions opt;
    opt.first_tick = k;
    opt.last_tick = k;
    CALLGRIND_START_INSTRUMENTATION;
    std::string phase;
    (void)ww::replay(scfg, stream, &probe, &probe, opt,
                     [&phase](std::uint64_t, const ww::TickPhase& p) { phase = ww::describe(p); });
    CALLGRIND_STOP_INSTRUMENTATION;
    std::printf("tick %llu: %s\n", static_cast<unsigned long long>(k), phase.c_str());
    return 0;
  }

  if (target == "cortex-m7") return ww::run_target(scfg, stream, topt, json);

  if (cpu == -2) cpu = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)) - 1;
  const std::vector<std::string> rt = ww::prepare_realtime(rt_priority, cpu);
  std::unique_ptr<ww::CacheEvictor> evictor;
  if (cold) evictor = std::make_unique<ww::CacheEvictor>(evict_mib);

  ww::ClockProbe probe;
  ww::CostTable table;
  std::vector<std::string> phases;
  ww::ReplayOptions opt;
  ww::RtPacer pacer;
  opt.before_step = [&evictor, &pacer] {
    pacer.rest();
    if (evictor) evictor->evict();
  };
  const std::uint64_t mismatches = ww::replay(
      scfg, stream, &probe, &probe, opt, [&](std::uint64_t k, const ww::TickPhase& p) {
        std::array<double, hal::kStageCount> st{};
        for (std::size_t i = 0; i < hal::kStageCount; ++i) st[i] = static_cast<double>(probe.stage_ns[i]) * 1e-3;
        table.add(k, p, static_cast<double>(probe.tick_ns) * 1e-3, st, probe.entries);
        if (!histogram_path.empty()) phases.emplace_back(ww::describe(p));
      });
  if (mismatches != 0) {
    std::fprintf(stderr, "windhover-wcet: the replay sent %llu rotor commands that differ from the recording\n",
                 static_cast<unsigned long long>(mismatches));
    return 1;
  }

  if (!histogram_path.empty()) {
    std::FILE* f = std::fopen(histogram_path.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "windhover-wcet: cannot write --histogram %s\n", histogram_path.c_str());
      return 2;
    }
    std::fprintf(f, "tick,us,phase\n");
    for (std::size_t i = 0; i < table.tick.size(); ++i) {
      std::fprintf(f, "%llu,%.3f,\"%s\"\n", static_cast<unsigned long long>(table.tick_index[i]), table.tick[i],
                   phases[i].c_str());
    }
    std::fclose(f);
  }

  const ww::Summary all = ww::summarize(table.tick);
  if (json) {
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
      const ww::Summary s = ww::summarize(table.stage[i]);
      nlohmann::json js = summary_json(s, "_us");
      js["ticks"] = s.n;
      js["in_worst_tick_us"] = table.worst_stages[i];
      stages[std::string(hal::kStageNames[i])] = js;
    }
    j["stages"] = stages;
    const ww::Summary lat = ww::summarize(table.latency);
    nlohmann::json jl = summary_json(lat, "_us");
    jl["worst_tick"] = table.worst_latency_tick;
    j["command_latency"] = jl;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }

  std::printf("windhover-wcet --target host: %llu ticks of %zu episodes%s\n",
              static_cast<unsigned long long>(all.n), stream.episodes.size(), cold ? " (cold cache)" : "");
  for (const std::string& line : rt) std::printf("  %s\n", line.c_str());
  std::printf("  %s\n", pacer.describe().c_str());
  std::printf("replay: every rotor command equals the recording's\n");
  std::printf("tick [us]: min %.2f  median %.2f  p99 %.2f  p99.9 %.2f  max %.2f\n", all.min, all.median,
              all.p99, all.p999, all.max);
  std::printf("worst tick %llu: %s\n", static_cast<unsigned long long>(table.worst_tick), table.worst_phase.c_str());
  const ww::Summary lat = ww::summarize(table.latency);
  std::printf("command latency [us] (the tick up to the rotor command and NodeStatus; learning runs after it): "
              "median %.2f  p99.9 %.2f  max %.2f (tick %llu)\n",
              lat.median, lat.p999, lat.max, static_cast<unsigned long long>(table.worst_latency_tick));
  std::printf("\n%-18s %8s %9s %9s %9s %9s %12s\n", "stage [us]", "ticks", "median", "p99", "p99.9", "max",
              "worst tick");
  for (std::size_t i = 0; i < hal::kStageCount; ++i) {
    const ww::Summary s = ww::summarize(table.stage[i]);
    std::printf("%-18s %8llu %9.2f %9.2f %9.2f %9.2f %12.2f\n", std::string(hal::kStageNames[i]).c_str(),
                static_cast<unsigned long long>(s.n), s.median, s.p99, s.p999, s.max, table.worst_stages[i]);
  }
  std::printf("\n%-28s %8s %9s %9s %9s %10s\n", "phase [us]", "ticks", "median", "p99.9", "max", "worst at");
  for (std::size_t c = 0; c < ww::kPhaseCategoryCount; ++c) {
    const ww::Summary s = ww::summarize(table.by_phase[c]);
    std::printf("%-28s %8llu %9.2f %9.2f %9.2f %10llu\n",
                std::string(ww::name(static_cast<ww::PhaseCategory>(c))).c_str(),
                static_cast<unsigned long long>(s.n), s.median, s.p999, s.max,
                static_cast<unsigned long long>(table.worst_in_phase[c]));
  }
  std::printf("\nhistogram of the tick time:\n");
  for (const std::string& line : ww::histogram(table.tick, "us")) std::printf("%s\n", line.c_str());
  return 0;
}
