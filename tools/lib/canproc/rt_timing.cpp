#include "tools/lib/canproc/rt_timing.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>

namespace windhover::tools {
namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_stop_signal(int) { g_stop = 1; }
}  // namespace

void prepare_realtime(const char* program, int rt_priority) noexcept {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    std::fprintf(stderr, "%s: warning: mlockall failed (%s); running unlocked\n", program,
                 std::strerror(errno));
  }
  if (rt_priority > 0) {
    sched_param sp{};
    sp.sched_priority = rt_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
      std::fprintf(stderr, "%s: warning: SCHED_FIFO %d refused (%s); normal scheduling\n",
                   program, rt_priority, std::strerror(errno));
    }
  }
}

void install_stop_handlers() noexcept {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof(sa));
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocked poll or sleep returns and sees the flag
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stop_requested() noexcept { return g_stop != 0; }

bool sleep_until_us(std::uint64_t deadline_us) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_us / 1'000'000u);
  ts.tv_nsec = static_cast<long>((deadline_us % 1'000'000u) * 1000u);
  for (;;) {
    if (g_stop != 0) return false;
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc == 0) return true;
    if (rc != EINTR) return true;  // cannot happen with a valid timespec; do not spin
  }
}

void LatenessStats::add(std::uint64_t lateness_us) noexcept {
  ++n_;
  if (lateness_us > threshold_us_) ++late_;
  if (lateness_us > worst_us_) worst_us_ = lateness_us;
  const std::uint64_t bin = lateness_us / kBin_us;
  ++bins_[bin < kBins ? bin : kBins - 1];
}

std::uint64_t LatenessStats::quantile_us(double p) const noexcept {
  if (n_ == 0) return 0;
  const double want = p * static_cast<double>(n_);
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBins; ++i) {
    seen += bins_[i];
    if (static_cast<double>(seen) >= want) {
      const std::uint64_t edge = (i + 1) * kBin_us;
      return edge < worst_us_ ? edge : worst_us_;
    }
  }
  return worst_us_;
}

}  // namespace windhover::tools
