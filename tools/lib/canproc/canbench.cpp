#include "tools/lib/canproc/canbench.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "hal/socketcan/socketcan_port.hpp"

namespace windhover::tools {

namespace sc = windhover::hal::socketcan;
using windhover::hal::CanFrame;
using windhover::hal::ReceivedFrame;
using windhover::hal::SendStatus;

namespace {


// IDs chosen away from the project's frames, so the benchmark can share a bus with a flight.
constexpr std::uint32_t kPingId = 0x7E0;
constexpr std::uint32_t kFloodId = 0x7E1;
constexpr std::uint32_t kEndId = 0x7E2;
constexpr std::uint32_t kPongId = 0x7E8;

CanFrame frame(std::uint32_t id, std::uint64_t seq) {
  CanFrame f;
  f.id = id;
  f.len = 8;
  std::memcpy(f.data.data(), &seq, sizeof(seq));
  return f;
}

std::uint64_t seq_of(const CanFrame& f) {
  std::uint64_t s = 0;
  std::memcpy(&s, f.data.data(), sizeof(s));
  return s;
}

bool send_blocking(sc::SocketCanPort& p, const CanFrame& f) {
  for (int tries = 0; tries < 100000; ++tries) {
    const SendStatus st = p.send(f);
    if (st == SendStatus::kOk) return true;
    if (st != SendStatus::kQueueFull) return false;
    p.wait_writable(10'000);
  }
  return false;
}

struct ChildReport {
  std::uint64_t received = 0;
  std::uint64_t kernel_drops = 0;
  std::uint64_t last_rx_us = 0;  ///< monotonic kernel stamp of the last flood frame
};

// The echo side: answers pings, counts flood frames, reports when the end frame comes.
[[noreturn]] void run_echo(const std::string& iface, int ready_fd, int report_fd) {
  sc::Options o;
  o.iface = iface;
  o.filters = {{kPingId, 0x7FF, false}, {kFloodId, 0x7FF, false}, {kEndId, 0x7FF, false}};
  o.receive_buffer_bytes = 4 << 20;  // the flood should measure the path, not a small queue
  auto opened = sc::SocketCanPort::open(o);
  const char ok = opened.port ? 'y' : 'n';
  if (write(ready_fd, &ok, 1) != 1 || !opened.port) _exit(2);
  sc::SocketCanPort& p = *opened.port;
  ChildReport rep;
  ReceivedFrame rf;
  for (;;) {
    if (!p.receive(rf)) {
      if (p.wait_readable(5'000'000) != sc::WaitResult::kReadable) _exit(3);  // parent gone
      continue;
    }
    if (rf.frame.id == kPingId) {
      if (!send_blocking(p, frame(kPongId, seq_of(rf.frame)))) _exit(4);
    } else if (rf.frame.id == kFloodId) {
      ++rep.received;
      rep.last_rx_us = rf.timestamp_us;
    } else if (rf.frame.id == kEndId) {
      rep.kernel_drops = p.stats().kernel_drops;
      if (write(report_fd, &rep, sizeof(rep)) != static_cast<ssize_t>(sizeof(rep))) _exit(5);
      _exit(0);
    }
  }
}

}  // namespace

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

int run_canbench(const CanbenchConfig& cfg, CanbenchResult& r, std::string& error) {
  const std::string& iface = cfg.iface;
  const std::uint64_t rounds = cfg.rounds;
  const std::uint64_t frames = cfg.frames;
  const std::uint64_t warmup = cfg.warmup;
  sc::Options o;
  o.iface = iface;
  o.filters = {{kPongId, 0x7FF, false}};
  auto opened = sc::SocketCanPort::open(o);
  if (!opened.port) {
    error = opened.error;
    return 2;
  }
  sc::SocketCanPort& port = *opened.port;

  int ready[2], report[2];
  if (pipe(ready) != 0 || pipe(report) != 0) {
    error = "pipe failed";
    return 2;
  }
  const pid_t child = fork();
  if (child < 0) {
    error = "fork failed";
    return 2;
  }
  if (child == 0) run_echo(iface, ready[1], report[1]);
  char ok = 'n';
  if (read(ready[0], &ok, 1) != 1 || ok != 'y') {
    error = "the echo process could not open " + iface;
    waitpid(child, nullptr, 0);
    return 2;
  }

  // What one system call costs here: clock_gettime is answered in user space (vDSO) on a
  // normal kernel but is a full system call under user-mode Linux, which explains the
  // difference between the two.
  constexpr int kClockReads = 20000;
  const std::uint64_t c0 = sc::monotonic_now_us();
  for (int i = 0; i < kClockReads; ++i) (void)sc::monotonic_now_us();
  const double clock_read_us = static_cast<double>(sc::monotonic_now_us() - c0) / kClockReads;

  // Round trips.
  std::vector<double> rtt_us;
  rtt_us.reserve(rounds);
  std::uint64_t lost = 0;
  for (std::uint64_t i = 0; i < warmup + rounds; ++i) {
    const std::uint64_t t0 = sc::monotonic_now_us();
    if (!send_blocking(port, frame(kPingId, i))) {
      error = "send failed on " + iface;
      kill(child, SIGKILL);
      return 1;
    }
    ReceivedFrame rf;
    bool answered = false;
    while (!answered) {
      if (port.receive(rf)) {
        answered = rf.frame.id == kPongId && seq_of(rf.frame) == i;
        continue;
      }
      if (port.wait_readable(1'000'000) != sc::WaitResult::kReadable) break;
    }
    const std::uint64_t t1 = sc::monotonic_now_us();
    if (!answered) {
      ++lost;
      continue;
    }
    if (i >= warmup) rtt_us.push_back(static_cast<double>(t1 - t0));
  }

  // Throughput.
  const std::uint64_t start_us = sc::monotonic_now_us();
  std::uint64_t sent = 0;
  for (; sent < frames; ++sent) {
    if (!send_blocking(port, frame(kFloodId, sent))) break;
  }
  const std::uint64_t sent_us = sc::monotonic_now_us();
  // The end marker can itself be dropped by a receiver the flood overran: repeat it until the
  // child reports (it reports on the first one it sees).
  ChildReport rep;
  bool reported = false;
  std::uint64_t end_markers = 0;
  for (int attempt = 0; attempt < 100 && !reported; ++attempt) {
    if (!send_blocking(port, frame(kEndId, 0))) break;
    ++end_markers;
    pollfd pfd{report[0], POLLIN, 0};
    if (poll(&pfd, 1, 100) == 1) {
      reported = read(report[0], &rep, sizeof(rep)) == static_cast<ssize_t>(sizeof(rep));
      break;
    }
  }
  if (!reported) kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  if (!reported || sent != frames || rep.received == 0) {
    error = "throughput run failed (sent " + std::to_string(sent) + " of " + std::to_string(frames) +
            ", report " + (reported ? "received" : "missing") + ")";
    return 1;
  }
  r.clock_read_us = clock_read_us;
  r.rtt_us = std::move(rtt_us);
  r.lost = lost;
  r.sent = sent;
  r.received = rep.received;
  r.receiver_kernel_drops = rep.kernel_drops;
  r.end_markers = end_markers;
  r.send_queue_full = port.stats().send_queue_full;
  r.rx_s = static_cast<double>(rep.last_rx_us - start_us) / 1e6;
  r.tx_s = static_cast<double>(sent_us - start_us) / 1e6;
  r.echo_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return 0;

}

nlohmann::json canbench_json(const std::string& iface, const CanbenchResult& r) {
  nlohmann::json j;
  j["program"] = "windhover-canbench";
  j["iface"] = iface;
  j["clock_gettime_us"] = r.clock_read_us;
  j["latency"] = {{"rounds", r.rtt_us.size()},
                  {"lost", r.lost},
                  {"rtt_min_us", quantile(r.rtt_us, 0.0)},
                  {"rtt_median_us", quantile(r.rtt_us, 0.5)},
                  {"rtt_p99_us", quantile(r.rtt_us, 0.99)},
                  {"rtt_max_us", quantile(r.rtt_us, 1.0)}};
  j["throughput"] = {{"frames_sent", r.sent},
                     {"frames_received", r.received},
                     {"receiver_kernel_drops", r.receiver_kernel_drops},
                     {"end_markers_sent", r.end_markers},  // all but the last one seen were dropped
                     {"send_queue_full", r.send_queue_full},
                     {"send_s", r.tx_s},
                     {"receive_s", r.rx_s},
                     {"sent_frames_per_s", static_cast<double>(r.sent) / r.tx_s},
                     {"received_frames_per_s", static_cast<double>(r.received) / r.rx_s}};
  return j;
}

void print_canbench(std::FILE* out, const std::string& iface, const CanbenchResult& r) {
  std::fprintf(out, "%s on %s (clock_gettime: %.2f us per call)\n", "windhover-canbench", iface.c_str(), r.clock_read_us);
  std::fprintf(out, "  round trip (%zu rounds, %llu lost): min %.0f us, median %.0f us, p99 %.0f us, max %.0f us\n",
              r.rtt_us.size(), static_cast<unsigned long long>(r.lost), quantile(r.rtt_us, 0.0),
              quantile(r.rtt_us, 0.5), quantile(r.rtt_us, 0.99), quantile(r.rtt_us, 1.0));
  std::fprintf(out, "  throughput: %llu frames sent in %.3f s (%.0f frames/s), %llu received "
              "(%.0f frames/s), %llu dropped by the receiver's socket\n",
              static_cast<unsigned long long>(r.sent), r.tx_s, static_cast<double>(r.sent) / r.tx_s,
              static_cast<unsigned long long>(r.received),
              static_cast<double>(r.received) / r.rx_s,
              static_cast<unsigned long long>(r.receiver_kernel_drops));
}

void print_canbench_json(std::FILE* out, const std::string& iface, const CanbenchResult& r) {
  std::fprintf(out, "%s\n", canbench_json(iface, r).dump().c_str());
}

}  // namespace windhover::tools
