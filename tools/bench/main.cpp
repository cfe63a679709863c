// windhover-canbench: throughput and round-trip latency of the SocketCAN path the two
// processes use (hal::socketcan::SocketCanPort, raw socket, kernel timestamps, poll waits).
//
// A child process opens its own port on the interface and echoes. The parent measures
//   latency:    send a ping, wait for the echo, CLOCK_MONOTONIC before and after; repeated;
//   throughput: send frames back to back (waiting for socket space when the kernel says it
//               is full), the child counts what it receives; rate = received frames over the
//               time from the first send to the child's last receive.
#include <cstdio>
#include <string>

#include "tools/bench/options.hpp"
#include "tools/lib/canproc/canbench.hpp"
#include "tools/lib/io/output_file.hpp"

namespace wt = windhover::tools;

int main(int argc, char** argv) {
  wt::CanbenchOptions opts;
  if (const auto p = wt::parse_canbench_options(argc, argv, opts); !p.run) return wt::finish(p);
  const wt::CanbenchConfig cfg{opts.iface, opts.rounds, opts.frames, opts.warmup};
  wt::CanbenchResult r;
  std::string error;
  if (const int code = wt::run_canbench(cfg, r, error); code != 0) {
    std::fprintf(stderr, "windhover-canbench: %s\n", error.c_str());
    return code;
  }
  if (opts.json) {
    wt::print_canbench_json(stdout, cfg.iface, r);
  } else {
    wt::print_canbench(stdout, cfg.iface, r);
  }
  if (!wt::stdout_ok("windhover-canbench")) return 2;
  return (r.echo_ok && r.lost == 0) ? 0 : 1;
}
