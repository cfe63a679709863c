// windhover-wcet: times the flight task (the firmware library as flown) tick by tick and stage
// by stage over a recorded sensor stream that drives every phase of the estimators, on the
// host (monotonic clock) or on the Cortex-M7 image in QEMU (instruction counts).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <valgrind/callgrind.h>

#include <cstdio>
#include <string>

#include "tools/cli/scenario_cli.hpp"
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
  CLI::App app{"windhover-wcet: time the flight task for worst-case execution, tick by tick and "
               "stage by stage, over a recorded sensor stream that drives every estimator phase "
               "(collecting, each kind of offline-training unit, online learning, all mu trials "
               "rejected, protection resets and the fallback to nominal, missed snapshots)."};
  wt::ScenarioFlags flags;
  flags.estimator = "neuro";
  flags.wind = "step";
  std::string target = "host";
  std::uint64_t ticks = 0;
  bool json = false;
  bool cold = false;
  std::size_t evict_mib = 64;
  int rt_priority = 80;
  int cpu = -2;
  std::string histogram_path;
  std::string stream_out;
  long long callgrind_tick = -1;
  std::string episodes = "plain,stuck,reset";
  ww::TargetOptions topt;
  ww::WorkSchedule sched;

  wt::add_scenario_flags(app, flags);
  app.add_option("--target", target, "host (monotonic clock) or cortex-m7 (the image in QEMU -icount)")
      ->check(CLI::IsMember({"host", "cortex-m7"}))
      ->capture_default_str();
  app.add_option("--ticks", ticks, "stream length: episodes of --duration are added until it has this many ticks "
                 "(default: 100000 on the host, 4500 = one plain, one stuck, one reset episode on cortex-m7)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{10'000'000}))
      ->capture_default_str();
  app.add_option("--episodes", episodes,
                 "the cycle of episode kinds: plain, stuck (from 5 s all mu trials rejected), "
                 "reset (stuck + alternating altitude: divergence resets)")
      ->capture_default_str();
  app.add_flag("--json", json, "print one JSON object on stdout");
  app.add_flag("--cold-cache", cold, "host: evict the caches before every tick (slow: a pass over --evict-mib)");
  app.add_option("--evict-mib", evict_mib, "host: size of the eviction buffer [MiB], above the last-level cache")
      ->capture_default_str();
  app.add_option("--rt-priority", rt_priority, "host: SCHED_FIFO priority (0: do not ask)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  app.add_option("--cpu", cpu, "host: pin to this CPU (-1: do not pin; default: the last CPU)");
  app.add_option("--histogram", histogram_path, "write the per-tick costs as CSV (tick,cost,phase) to FILE");
  app.add_option("--stream-out", stream_out, "write the recorded stream (binary, for the Cortex-M7 image) to FILE");
  app.add_option("--callgrind-tick", callgrind_tick,
                 "host: run tick K alone under callgrind's collection, one dump per stage "
                 "(run inside valgrind --tool=callgrind --collect-atstart=no --instr-atstart=no; "
                 "tools/wcet/callgrind-tick.sh does it)");
  app.add_option("--batch-units", sched.batch_units_per_tick,
                 "offline training units per tick (0: the bank's default, 4)")
      ->check(CLI::Range(0, 1000));
  app.add_option("--batch-rows", sched.batch.accumulate_rows,
                 "rows per accumulate unit, 1..50, row by row (0: 50 rows, one blocked update)")
      ->check(CLI::Range(0, 50));
  app.add_option("--batch-trial-rows", sched.batch.trial_rows, "rows per trial-error unit, 1..50 (0: 50)")
      ->check(CLI::Range(0, 50));
  app.add_option("--batch-factor-macs", sched.batch.factor_macs,
                 "multiply-adds per unit of a resumable LDL' factorisation (0: one unit, Eigen's LDLT)")
      ->check(CLI::Range(0, 10'000'000));
  app.add_option("--batch-tick-budget", sched.batch.tick_budget,
                 "packing: as many offline-training units per tick as fit this cost budget after the tick's "
                 "online learning (counted rows, multiply-adds and trials weighed in Cortex-M7 instructions, "
                 "nn::WorkCosts; needs --batch-factor-macs > 0); 0: --batch-units units per tick")
      ->check(CLI::Range(0L, 100'000'000L));
  app.add_option("--online-trials", sched.online_trials_per_tick,
                 "online mu trials per tick for the three networks together, each at least one (0: no shared bound)")
      ->check(CLI::Range(0, 100));
  ww::add_target_flags(app, topt);
  CLI11_PARSE(app, argc, argv);

  if (sched.batch.tick_budget > 0 && (sched.batch.accumulate_rows == 0 || sched.batch.trial_rows == 0 ||
                                      sched.batch.factor_macs == 0)) {
    std::fprintf(stderr, "windhover-wcet: --batch-tick-budget needs --batch-rows, --batch-trial-rows and "
                         "--batch-factor-macs (the units it packs)\n");
    return 2;
  }
  ww::StreamConfig scfg;
  scfg.scenario = wt::to_scenario(flags);
  scfg.schedule = sched;
  scfg.min_ticks = ticks != 0 ? ticks : (target == "cortex-m7" ? 4500 : 100'000);
  scfg.cycle.clear();
  {
    std::size_t pos = 0;
    while (pos <= episodes.size()) {
      const std::size_t comma = episodes.find(',', pos);
      const std::string item = episodes.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
      if (item == "plain") scfg.cycle.push_back(ww::Episode::kPlain);
      else if (item == "stuck") scfg.cycle.push_back(ww::Episode::kStuck);
      else if (item == "reset") scfg.cycle.push_back(ww::Episode::kReset);
      else {
        std::fprintf(stderr, "windhover-wcet: --episodes: unknown kind '%s' (plain, stuck, reset)\n", item.c_str());
        return 2;
      }
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
  }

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
