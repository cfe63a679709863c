// windhover-wcet: times the flight task (the firmware library as flown) tick by tick and stage
// by stage over a recorded sensor stream that drives every phase of the estimators, on the
// host (monotonic clock) or on the Cortex-M7 image in QEMU (instruction counts).
#include <cstdio>
#include <string>

#include "tools/lib/io/input_file.hpp"
#include "tools/lib/io/output_file.hpp"
#include "tools/lib/timing/callgrind_tick.hpp"
#include "tools/lib/timing/host_report.hpp"
#include "tools/lib/timing/host_timing.hpp"
#include "tools/lib/timing/replay.hpp"
#include "tools/lib/timing/stream.hpp"
#include "tools/lib/timing/target.hpp"
#include "tools/wcet/options.hpp"

namespace wt = windhover::tools;
namespace ww = windhover::tools::wcet;
namespace hal = windhover::hal;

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

  if (std::string error; !wt::check_output_paths({{"--image", topt.image}, {"--scenario", o.scenario_path}},
                                                  {{"--histogram", histogram_path}, {"--stream-out", stream_out}}, error)) {
    std::fprintf(stderr, "windhover-wcet: cannot write %s\n", error.c_str());
    return 2;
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
    const std::string phase = ww::callgrind_tick(scfg, stream, k);
    std::printf("tick %llu: %s\n", static_cast<unsigned long long>(k), phase.c_str());
    return wt::stdout_ok("windhover-wcet") ? 0 : 2;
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

  // The report first: a failing standard output leaves neither --histogram nor --stream-out.
  if (json) {
    ww::print_host_timing_json(stdout, table);
  } else {
    ww::print_host_timing(stdout, table, stream, cold, rt, pacer.describe());
  }
  if (!wt::stdout_ok("windhover-wcet")) {
    if (!stream_out.empty() && !wt::is_special_file(stream_out)) std::remove(stream_out.c_str());
    return 2;
  }
  if (!histogram_path.empty() && !ww::write_histogram_csv(histogram_path, table, phases)) {
    std::fprintf(stderr, "windhover-wcet: cannot write --histogram %s\n", histogram_path.c_str());
    return 2;
  }
  return 0;
}
