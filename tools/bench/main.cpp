// windhover-canbench: throughput and round-trip latency of the SocketCAN path the two
// processes use (hal::socketcan::SocketCanPort, raw socket, kernel timestamps, poll waits).
//
// A child process opens its own port on the interface and echoes. The parent measures
//   latency:    send a ping, wait for the echo, CLOCK_MONOTONIC before and after; repeated;
//   throughput: send frames back to back (waiting for socket space when the kernel says it
//               is full), the child counts what it receives; rate = received frames over the
//               time from the first send to the child's last receive.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "hal/socketcan/socketcan_port.hpp"
#include "tools/bench/options.hpp"
#include "tools/io/output_file.hpp"

namespace sc = windhover::hal::socketcan;
using windhover::hal::CanFrame;
using windhover::hal::ReceivedFrame;
using windhover::hal::SendStatus;

namespace {

constexpr const char* kProgram = "windhover-canbench";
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

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  // Nearest rank: the smallest value with at least p of the samples at or below it.
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

}  // namespace

int main(int argc, char** argv) {
  windhover::tools::CanbenchOptions opts;
  if (const auto p = windhover::tools::parse_canbench_options(argc, argv, opts); !p.run) {
    return windhover::tools::finish(p);
  }
  const std::string& iface = opts.iface;
  const std::uint64_t rounds = opts.rounds;
  const std::uint64_t frames = opts.frames;
  const std::uint64_t warmup = opts.warmup;
  const bool json = opts.json;

  sc::Options o;
  o.iface = iface;
  o.filters = {{kPongId, 0x7FF, false}};
  auto opened = sc::SocketCanPort::open(o);
  if (!opened.port) {
    std::fprintf(stderr, "%s: %s\n", kProgram, opened.error.c_str());
    return 2;
  }
  sc::SocketCanPort& port = *opened.port;

  int ready[2], report[2];
  if (pipe(ready) != 0 || pipe(report) != 0) {
    std::fprintf(stderr, "%s: pipe failed\n", kProgram);
    return 2;
  }
  const pid_t child = fork();
  if (child < 0) {
    std::fprintf(stderr, "%s: fork failed\n", kProgram);
    return 2;
  }
  if (child == 0) run_echo(iface, ready[1], report[1]);
  char ok = 'n';
  if (read(ready[0], &ok, 1) != 1 || ok != 'y') {
    std::fprintf(stderr, "%s: the echo process could not open %s\n", kProgram, iface.c_str());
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
      std::fprintf(stderr, "%s: send failed on %s\n", kProgram, iface.c_str());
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
    std::fprintf(stderr, "%s: throughput run failed (sent %llu of %llu, report %s)\n", kProgram,
                 static_cast<unsigned long long>(sent), static_cast<unsigned long long>(frames),
                 reported ? "received" : "missing");
    return 1;
  }
  const double rx_s = static_cast<double>(rep.last_rx_us - start_us) / 1e6;
  const double tx_s = static_cast<double>(sent_us - start_us) / 1e6;

  nlohmann::json j;
  j["program"] = kProgram;
  j["iface"] = iface;
  j["clock_gettime_us"] = clock_read_us;
  j["latency"] = {{"rounds", rtt_us.size()},
                  {"lost", lost},
                  {"rtt_min_us", quantile(rtt_us, 0.0)},
                  {"rtt_median_us", quantile(rtt_us, 0.5)},
                  {"rtt_p99_us", quantile(rtt_us, 0.99)},
                  {"rtt_max_us", quantile(rtt_us, 1.0)}};
  j["throughput"] = {{"frames_sent", sent},
                     {"frames_received", rep.received},
                     {"receiver_kernel_drops", rep.kernel_drops},
                     {"end_markers_sent", end_markers},  // all but the last one seen were dropped
                     {"send_queue_full", port.stats().send_queue_full},
                     {"send_s", tx_s},
                     {"receive_s", rx_s},
                     {"sent_frames_per_s", static_cast<double>(sent) / tx_s},
                     {"received_frames_per_s", static_cast<double>(rep.received) / rx_s}};
  if (json) {
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("%s on %s (clock_gettime: %.2f us per call)\n", kProgram, iface.c_str(), clock_read_us);
    std::printf("  round trip (%zu rounds, %llu lost): min %.0f us, median %.0f us, p99 %.0f us, max %.0f us\n",
                rtt_us.size(), static_cast<unsigned long long>(lost), quantile(rtt_us, 0.0),
                quantile(rtt_us, 0.5), quantile(rtt_us, 0.99), quantile(rtt_us, 1.0));
    std::printf("  throughput: %llu frames sent in %.3f s (%.0f frames/s), %llu received "
                "(%.0f frames/s), %llu dropped by the receiver's socket\n",
                static_cast<unsigned long long>(sent), tx_s, static_cast<double>(sent) / tx_s,
                static_cast<unsigned long long>(rep.received),
                static_cast<double>(rep.received) / rx_s,
                static_cast<unsigned long long>(rep.kernel_drops));
  }
  if (!windhover::tools::stdout_ok(kProgram)) return 2;
  return (WIFEXITED(status) && WEXITSTATUS(status) == 0 && lost == 0) ? 0 : 1;
}
