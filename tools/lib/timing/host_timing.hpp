// Host side of windhover-wcet: the clock probe, the real-time set-up, the cache eviction and
// the statistics of a timed replay.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>


#include "tools/lib/timing/replay.hpp"

namespace windhover::tools::wcet {

/// Stage times of one tick on CLOCK_MONOTONIC [ns] (one clock read per boundary).
class ClockProbe final : public CountingProbe {
 public:
  void begin_tick() noexcept override;
  void enter(hal::Stage s) noexcept override;
  void end_tick() noexcept override;
  std::uint64_t tick_ns = 0;
  std::array<std::uint64_t, hal::kStageCount> stage_ns{};

 private:
  std::uint64_t t0_ = 0;
  std::uint64_t last_ = 0;
  int current_ = -1;
};

/// What the process was allowed: each line says what was asked and what happened.
std::vector<std::string> prepare_realtime(int rt_priority, int cpu);

/// Keeps a SCHED_FIFO replay under the kernel's real-time throttling: Linux lets real-time tasks
/// run sched_rt_runtime_us of every sched_rt_period_us (950 ms of 1 s by default) and then
/// stops them for the rest of the period, which a replay that never sleeps would see as a tick
/// of ~50 ms. rest() (called between ticks, outside the timed step) sleeps for the throttled
/// share of a period after every half of the allowed runtime. Does nothing without SCHED_FIFO
/// or when the limit is off (-1).
class RtPacer {
 public:
  RtPacer();
  void rest() noexcept;
  [[nodiscard]] bool active() const noexcept { return busy_limit_ns_ > 0; }
  [[nodiscard]] std::string describe() const;

 private:
  std::int64_t busy_limit_ns_ = 0;
  std::int64_t sleep_ns_ = 0;
  std::uint64_t since_ = 0;
  std::uint64_t rests_ = 0;
};

/// Writes one byte per cache line of a buffer larger than the last-level cache.
class CacheEvictor {
 public:
  explicit CacheEvictor(std::size_t mib);
  void evict() noexcept;

 private:
  std::vector<std::uint8_t> buf_;
  std::uint8_t v_ = 0;
};

/// Quantiles of a sample set (nearest rank).
struct Summary {
  std::uint64_t n = 0;
  double min = 0, median = 0, p99 = 0, p999 = 0, max = 0;
};
Summary summarize(std::vector<double> v);

/// Whether a stage runs after the rotor command (the learning and offline training stages, the
/// EKF's update).
[[nodiscard]] bool after_command(hal::Stage s) noexcept;

/// Per tick and per stage costs (microseconds on the host, instructions on the target), the
/// phase of each tick, and the worst tick.
struct CostTable {
  std::vector<double> tick;
  std::vector<std::uint64_t> tick_index;
  std::array<std::vector<double>, hal::kStageCount> stage;
  std::array<std::vector<double>, kPhaseCategoryCount> by_phase;
  std::array<std::uint64_t, kPhaseCategoryCount> worst_in_phase{};
  std::array<double, kPhaseCategoryCount> worst_in_phase_cost{};
  std::uint64_t worst_tick = 0;
  double worst_cost = -1;
  std::string worst_phase;
  std::array<double, hal::kStageCount> worst_stages{};
  /// The command's latency per tick: the tick up to the rotor command's send and the
  /// NodeStatus, i.e. every stage but the learning and training ones, which the flight task
  /// runs after the command (firmware/app/flight_task.hpp).
  std::vector<double> latency;
  std::uint64_t worst_latency_tick = 0;
  double worst_latency = -1;

  void add(std::uint64_t k, const TickPhase& p, double total,
           const std::array<double, hal::kStageCount>& stage_cost,
           const std::array<std::uint8_t, hal::kStageCount>& entries);
};

/// A log-spaced histogram of the tick costs, as text lines.
std::vector<std::string> histogram(const std::vector<double>& v, const char* unit);

}  // namespace windhover::tools::wcet
