// Replays a recorded stream into fresh flight tasks (the firmware library as flown), one
// episode after another, and tells an observer what each tick did. The probe sees every stage
// boundary; the observer gets the tick's phase.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "firmware/estimation/mode.hpp"
#include "hal/stage_probe.hpp"
#include "tools/lib/timing/stream.hpp"

namespace windhover::tools::wcet {

/// What the estimators did in one tick (from their state and counters around step()).
struct TickPhase {
  bool snapshot = true;           ///< a sensor snapshot arrived (else the estimates are held)
  bool neuro = false;
  estimation::Mode estimator = estimation::Mode::kNeuro;  ///< what runs in the slot
  std::array<std::uint8_t, 3> before{};  ///< EstimatorPhase of mass, X, Y before the tick
  std::array<std::uint8_t, 3> after{};
  std::array<std::uint8_t, 3> trials{};  ///< online mu trials this tick
  std::array<bool, 3> reset{};           ///< the protection layer reset the network
  std::array<std::uint8_t, 3> units{};   ///< batch units: accumulate, solve, trial
  int batch_owner = -1;                  ///< network in offline training (0 mass, 1 X, 2 Y)
  int max_trials = 4;
};

/// Categories for the per-phase table (a tick is in the first that applies).
enum class PhaseCategory : std::uint8_t {
  kReset, kOfflineSolve, kOfflineAccumulate, kOfflineTrial, kOnlineAllTrials, kOnline,
  kCollecting, kHeld, kBaseline,  ///< kBaseline: a slot without learning phases (nominal, oracle, dob, rls)
};
inline constexpr std::size_t kPhaseCategoryCount = 9;
std::string_view name(PhaseCategory c) noexcept;
PhaseCategory category(const TickPhase& p) noexcept;
/// e.g. "offline_training[mass]: accumulate x4; online[dist_x 4 trials, dist_y 4 trials]".
std::string describe(const TickPhase& p);

/// Counts stage entries per tick (the probe the timing probes derive from).
class CountingProbe : public hal::StageProbe {
 public:
  CountingProbe() = default;
  CountingProbe(const CountingProbe&) = default;
  CountingProbe& operator=(const CountingProbe&) = default;
  virtual ~CountingProbe() = default;
  void begin_tick() noexcept override { entries.fill(0); }
  void enter(hal::Stage s) noexcept override { ++entries[static_cast<std::size_t>(s)]; }
  void end_tick() noexcept override {}
  std::array<std::uint8_t, hal::kStageCount> entries{};
};

struct ReplayOptions {
  std::uint64_t first_tick = 0;     ///< ticks before this run untimed (probe detached)
  std::uint64_t last_tick = ~0ull;  ///< inclusive
  std::function<void()> before_step;  ///< e.g. evict the caches (outside the probe's tick)
};

/// Runs the stream; observer(k, phase) after every tick from first_tick. The probe must call
/// through to counts (windhover-wcet's probes wrap a CountingProbe) for units to be filled.
/// Returns the number of ticks whose rotor command differs from the recording (0 expected).
std::uint64_t replay(const StreamConfig& cfg, const Stream& s, hal::StageProbe* probe,
                     const CountingProbe* counts, const ReplayOptions& opt,
                     const std::function<void(std::uint64_t, const TickPhase&)>& observer);

}  // namespace windhover::tools::wcet
