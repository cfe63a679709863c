// Offline replay speed (Google Benchmark): a 15 s trace of the default scenario (helical
// lemniscate, payload step), recorded in-process, replayed through the flight task as
// windhover-replay does (parsed once; the replay itself is timed). items_per_second is control
// ticks per second. A benchmark, not a test: run it by hand, quote medians.
//   build/bin/windhover_replay_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "tools/lib/io/candump_log.hpp"
#include "tools/lib/replay/replay.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"

namespace {

namespace wt = windhover::tools;
using windhover::estimation::Mode;

// The bus of a flight, as candump text.
class TextTrace final : public windhover::hal::BusObserver {
 public:
  void on_frame(const windhover::hal::ReceivedFrame& f, std::size_t) noexcept override {
    w_.write(f.timestamp_us, "vcan0", f.frame);
  }
  std::string text() const { return os_.str(); }

 private:
  std::ostringstream os_;
  wt::CandumpWriter w_{os_};
};

wt::Scenario scenario(Mode m) {
  wt::Scenario sc;
  sc.estimator = m;
  sc.duration_s = 15.0;
  return sc;
}

const wt::TraceFile& trace_of(Mode m) {
  static std::map<Mode, wt::TraceFile> cache;
  auto it = cache.find(m);
  if (it == cache.end()) {
    TextTrace t;
    wt::run_scenario(scenario(m), nullptr, &t);
    std::istringstream is(t.text());
    it = cache.emplace(m, wt::read_trace(is, "bench")).first;
  }
  return it->second;
}

void BM_Replay15s(benchmark::State& state, Mode m) {
  const wt::TraceFile& trace = trace_of(m);
  const windhover::app::FlightConfig cfg = wt::flight_config(scenario(m));
  std::uint64_t ticks = 0;
  for (auto _ : state) {
    std::string error;
    const auto r = wt::replay_trace(trace, cfg, {}, error);
    if (!r || !r->match()) {
      state.SkipWithError("the replay did not match");
      return;
    }
    ticks += r->ticks;
    benchmark::DoNotOptimize(r->equal);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(ticks));
  state.counters["ticks"] = static_cast<double>(ticks) / static_cast<double>(state.iterations());
}

void BM_Parse15s(benchmark::State& state) {
  TextTrace t;
  wt::run_scenario(scenario(Mode::kNominal), nullptr, &t);
  const std::string text = t.text();
  std::size_t lines = 0;
  for (auto _ : state) {
    std::istringstream is(text);
    const wt::TraceFile f = wt::read_trace(is, "bench");
    lines += f.lines;
    benchmark::DoNotOptimize(f.records.size());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(lines));
}

BENCHMARK_CAPTURE(BM_Replay15s, nominal, Mode::kNominal)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Replay15s, neuro, Mode::kNeuro)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Parse15s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
