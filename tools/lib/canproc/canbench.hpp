// windhover-canbench's measurement: throughput and round-trip latency of the SocketCAN path the
// two processes use (hal::socketcan::SocketCanPort, raw socket, kernel timestamps, poll waits).
//
// A child process opens its own port on the interface and echoes. The parent measures
//   latency:    send a ping, wait for the echo, CLOCK_MONOTONIC before and after; repeated;
//   throughput: send frames back to back (waiting for socket space when the kernel says it
//               is full), the child counts what it receives; rate = received frames over the
//               time from the first send to the child's last receive.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace windhover::tools {

struct CanbenchConfig {
  std::string iface;
  std::uint64_t rounds = 0;  ///< timed round trips
  std::uint64_t frames = 0;  ///< frames of the throughput flood
  std::uint64_t warmup = 0;  ///< untimed round trips first
};

struct CanbenchResult {
  double clock_read_us = 0.0;   ///< one clock_gettime (a system call under user-mode Linux)
  std::vector<double> rtt_us;   ///< the timed round trips
  std::uint64_t lost = 0;       ///< pings without an echo within 1 s
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  std::uint64_t receiver_kernel_drops = 0;
  std::uint64_t end_markers = 0;  ///< all but the last one seen were dropped
  std::uint64_t send_queue_full = 0;
  double tx_s = 0.0;  ///< first send to last send
  double rx_s = 0.0;  ///< first send to the echo's last receive
  bool echo_ok = false;  ///< the echo process exited cleanly
};

/// Runs both measurements on cfg.iface. 0 when they ran; else 2 (set-up: socket, pipe, fork,
/// the echo's port) or 1 (a send failed, the throughput run failed), with error set.
int run_canbench(const CanbenchConfig& cfg, CanbenchResult& r, std::string& error);

/// Nearest-rank quantile: the smallest sample with at least p of the samples at or below it.
double quantile(std::vector<double> v, double p);

nlohmann::json canbench_json(const std::string& iface, const CanbenchResult& r);
/// canbench_json on one line of out (windhover-canbench --json).
void print_canbench_json(std::FILE* out, const std::string& iface, const CanbenchResult& r);
void print_canbench(std::FILE* out, const std::string& iface, const CanbenchResult& r);

}  // namespace windhover::tools
