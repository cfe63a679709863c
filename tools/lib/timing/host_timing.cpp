#include "tools/lib/timing/host_timing.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace windhover::tools::wcet {

namespace {
std::uint64_t now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000u + static_cast<std::uint64_t>(ts.tv_nsec);
}
}  // namespace

void ClockProbe::begin_tick() noexcept {
  CountingProbe::begin_tick();
  stage_ns.fill(0);
  current_ = -1;
  t0_ = now_ns();
  last_ = t0_;
}

void ClockProbe::enter(hal::Stage s) noexcept {
  const std::uint64_t t = now_ns();
  if (current_ >= 0) stage_ns[static_cast<std::size_t>(current_)] += t - last_;
  last_ = t;
  current_ = static_cast<int>(s);
  CountingProbe::enter(s);
}

void ClockProbe::end_tick() noexcept {
  const std::uint64_t t = now_ns();
  if (current_ >= 0) stage_ns[static_cast<std::size_t>(current_)] += t - last_;
  tick_ns = t - t0_;
  current_ = -1;
}

std::vector<std::string> prepare_realtime(int rt_priority, int cpu) {
  std::vector<std::string> out;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    out.emplace_back("mlockall: memory locked");
  } else {
    out.emplace_back(std::string("mlockall: not permitted (") + std::strerror(errno) + "), memory not locked");
  }
  if (rt_priority > 0) {
    sched_param sp{};
    sp.sched_priority = rt_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
      out.emplace_back("SCHED_FIFO priority " + std::to_string(rt_priority));
    } else {
      out.emplace_back(std::string("SCHED_FIFO: not permitted (") + std::strerror(errno) +
                       "), normal scheduling");
    }
  } else {
    out.emplace_back("SCHED_FIFO: not asked (--rt-priority 0)");
  }
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(cpu), &set);
    if (sched_setaffinity(0, sizeof(set), &set) == 0) {
      out.emplace_back("pinned to CPU " + std::to_string(cpu));
    } else {
      out.emplace_back(std::string("CPU pinning: not permitted (") + std::strerror(errno) + ")");
    }
  } else {
    out.emplace_back("CPU pinning: not asked (--cpu -1)");
  }
  return out;
}

namespace {
long read_proc_long(const char* path) noexcept {
  std::FILE* f = std::fopen(path, "r");
  if (f == nullptr) return 0;
  long v = 0;
  if (std::fscanf(f, "%ld", &v) != 1) v = 0;
  std::fclose(f);
  return v;
}
}  // namespace

RtPacer::RtPacer() {
  if (sched_getscheduler(0) != SCHED_FIFO) return;
  const long runtime_us = read_proc_long("/proc/sys/kernel/sched_rt_runtime_us");
  const long period_us = read_proc_long("/proc/sys/kernel/sched_rt_period_us");
  if (runtime_us <= 0 || period_us <= runtime_us) return;  // -1: no throttling
  busy_limit_ns_ = static_cast<std::int64_t>(runtime_us) * 1000 / 2;
  sleep_ns_ = static_cast<std::int64_t>(period_us - runtime_us) * 1000 + 10'000'000;
  since_ = now_ns();
}

void RtPacer::rest() noexcept {
  if (busy_limit_ns_ <= 0) return;
  if (static_cast<std::int64_t>(now_ns() - since_) < busy_limit_ns_) return;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(sleep_ns_ / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(sleep_ns_ % 1'000'000'000);
  while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
  }
  ++rests_;
  since_ = now_ns();
}

std::string RtPacer::describe() const {
  if (busy_limit_ns_ <= 0) return "real-time throttling: not pacing (no SCHED_FIFO or no limit)";
  return "real-time throttling: slept " + std::to_string(sleep_ns_ / 1'000'000) + " ms between ticks after every " +
         std::to_string(busy_limit_ns_ / 1'000'000) + " ms of running (" + std::to_string(rests_) +
         " times), below the kernel's sched_rt_runtime_us";
}

CacheEvictor::CacheEvictor(std::size_t mib) : buf_(mib << 20, 0) {}

void CacheEvictor::evict() noexcept {
  ++v_;
  volatile std::uint8_t* p = buf_.data();
  for (std::size_t i = 0; i < buf_.size(); i += 64) p[i] = v_;
}

Summary summarize(std::vector<double> v) {
  Summary s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto q = [&v](double p) {
    const double r = std::ceil(p * static_cast<double>(v.size()));
    const std::size_t i = r < 1 ? 0 : static_cast<std::size_t>(r) - 1;
    return v[std::min(i, v.size() - 1)];
  };
  s.min = v.front();
  s.median = q(0.5);
  s.p99 = q(0.99);
  s.p999 = q(0.999);
  s.max = v.back();
  return s;
}

bool after_command(hal::Stage s) noexcept {
  switch (s) {
    case hal::Stage::kMassLearn:
    case hal::Stage::kDistXLearn:
    case hal::Stage::kDistYLearn:
    case hal::Stage::kTrainAccumulate:
    case hal::Stage::kTrainSolve:
    case hal::Stage::kTrainTrial:
    // The aiding messages and the EKF's horizon, fusion and output replay (NavInput::update,
    // after the command).
    case hal::Stage::kNavAidingDecode:
    case hal::Stage::kNavPredict:
    case hal::Stage::kNavFuseGnss:
    case hal::Stage::kNavFuseMocap:
    case hal::Stage::kNavFuseBaro:
    case hal::Stage::kNavFuseMag:
    case hal::Stage::kNavOutput: return true;
    default: return false;
  }
}

void CostTable::add(std::uint64_t k, const TickPhase& p, double total,
                    const std::array<double, hal::kStageCount>& stage_cost,
                    const std::array<std::uint8_t, hal::kStageCount>& entries) {
  tick.push_back(total);
  tick_index.push_back(k);
  double after = 0;
  for (std::size_t i = 0; i < hal::kStageCount; ++i) {
    if (after_command(static_cast<hal::Stage>(i))) after += stage_cost[i];
  }
  const double lat = total - after;
  latency.push_back(lat);
  if (lat > worst_latency) {
    worst_latency = lat;
    worst_latency_tick = k;
  }
  for (std::size_t i = 0; i < hal::kStageCount; ++i) {
    if (entries[i] != 0) stage[i].push_back(stage_cost[i]);
  }
  const auto c = static_cast<std::size_t>(category(p));
  by_phase[c].push_back(total);
  if (total > worst_in_phase_cost[c]) {
    worst_in_phase_cost[c] = total;
    worst_in_phase[c] = k;
  }
  if (total > worst_cost) {
    worst_cost = total;
    worst_tick = k;
    worst_phase = describe(p);
    worst_stages = stage_cost;
  }
}

std::vector<std::string> histogram(const std::vector<double>& v, const char* unit) {
  std::vector<std::string> out;
  if (v.empty()) return out;
  const double lo = std::max(*std::min_element(v.begin(), v.end()), 1e-9);
  const double hi = *std::max_element(v.begin(), v.end());
  constexpr int kBins = 24;
  const double step = std::log(hi / lo) / kBins + 1e-12;
  std::array<std::uint64_t, kBins> bins{};
  for (double x : v) {
    int b = static_cast<int>(std::log(std::max(x, lo) / lo) / step);
    bins[static_cast<std::size_t>(std::clamp(b, 0, kBins - 1))]++;
  }
  const std::uint64_t peak = *std::max_element(bins.begin(), bins.end());
  for (int b = 0; b < kBins; ++b) {
    const double a = lo * std::exp(step * b);
    const double z = lo * std::exp(step * (b + 1));
    const std::uint64_t n = bins[static_cast<std::size_t>(b)];
    const int bar = n == 0 ? 0 : std::max(1, static_cast<int>(50.0 * static_cast<double>(n) / static_cast<double>(peak)));
    char line[160];
    std::snprintf(line, sizeof line, "%12.2f - %12.2f %s %8llu %s", a, z, unit,
                  static_cast<unsigned long long>(n), std::string(static_cast<std::size_t>(bar), '#').c_str());
    out.emplace_back(line);
  }
  return out;
}

}  // namespace windhover::tools::wcet
