// Fixed-rate loops on an absolute clock: sleep to the next deadline with
// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) (so a late tick does not push every later
// one back), and the lateness statistics of such a loop.
#pragma once

#include <array>
#include <cstdint>

namespace windhover::tools {

/// Sleeps until deadline_us on CLOCK_MONOTONIC. false when a stop signal arrived first.
bool sleep_until_us(std::uint64_t deadline_us) noexcept;

/// Lateness of a loop's wake-ups against their deadlines: a histogram with 10 us bins, so
/// adding a sample never allocates (the loop runs beside the flight task).
class LatenessStats {
 public:
  static constexpr std::uint64_t kBin_us = 10;
  static constexpr std::size_t kBins = 10'000;  ///< up to 100 ms, the rest in the last bin

  explicit LatenessStats(std::uint64_t late_threshold_us) noexcept : threshold_us_(late_threshold_us) {}
  void add(std::uint64_t lateness_us) noexcept;

  [[nodiscard]] std::uint64_t ticks() const noexcept { return n_; }
  /// Ticks that woke more than the threshold after their deadline.
  [[nodiscard]] std::uint64_t late_ticks() const noexcept { return late_; }
  [[nodiscard]] std::uint64_t worst_us() const noexcept { return worst_us_; }
  [[nodiscard]] std::uint64_t threshold_us() const noexcept { return threshold_us_; }
  /// Upper edge of the bin holding the p-quantile (0 < p <= 1) [us]; 0 without samples.
  [[nodiscard]] std::uint64_t quantile_us(double p) const noexcept;

 private:
  std::uint64_t threshold_us_;
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t n_ = 0;
  std::uint64_t late_ = 0;
  std::uint64_t worst_us_ = 0;
};

/// Real-time set-up of a process: lock its memory (a page fault in the loop would be a late
/// tick) and, with rt_priority > 0, run it SCHED_FIFO. Failures are warnings on stderr,
/// prefixed with program: the process runs on, unlocked or normally scheduled.
void prepare_realtime(const char* program, int rt_priority) noexcept;

/// SIGINT and SIGTERM set a flag (and interrupt sleeps and polls) instead of killing the
/// process, so it can print its summary and close its log.
void install_stop_handlers() noexcept;
[[nodiscard]] bool stop_requested() noexcept;

}  // namespace windhover::tools
