#include "tools/lib/timing/callgrind_tick.hpp"

#include <valgrind/callgrind.h>

#include "hal/stage_probe.hpp"
#include "tools/lib/timing/replay.hpp"

namespace windhover::tools::wcet {

namespace {

/// Under callgrind: one dump per stage of one tick (the dumps' totals are its instructions).
class CallgrindProbe final : public CountingProbe {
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

}  // namespace

std::string callgrind_tick(const StreamConfig& scfg, const Stream& stream, std::uint64_t k) {
  CallgrindProbe probe;
  ReplayOptions opt;
  opt.first_tick = k;
  opt.last_tick = k;
  CALLGRIND_START_INSTRUMENTATION;
  std::string phase;
  (void)replay(scfg, stream, &probe, &probe, opt,
              [&phase](std::uint64_t, const TickPhase& p) { phase = describe(p); });
  CALLGRIND_STOP_INSTRUMENTATION;
  return phase;
}

}  // namespace windhover::tools::wcet
