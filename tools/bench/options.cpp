#include "tools/bench/options.hpp"

#include <CLI/CLI.hpp>

#include "tools/lib/cli/checks.hpp"

namespace windhover::tools {

CliParse parse_canbench_options(int argc, const char* const* argv, CanbenchOptions& o) {
  CLI::App app{"windhover-canbench: SocketCAN throughput (frames/s) and round-trip latency "
               "(median, p99) between two processes on one CAN interface."};
  app.add_option("--iface", o.iface, "CAN interface")->check(iface_name())->capture_default_str();
  // whole_number: CLI11 alone would wrap "-1" to 2^64-1 (for --warmup: round trips forever).
  app.add_option("--rounds", o.rounds, "ping/echo round trips to time")
      ->transform(whole_number(1, 100'000'000))
      ->capture_default_str();
  app.add_option("--frames", o.frames, "frames to send for the throughput run")
      ->transform(whole_number(1, 1'000'000'000))
      ->capture_default_str();
  app.add_option("--warmup", o.warmup, "round trips before timing starts")
      ->transform(whole_number(0, 100'000'000))
      ->capture_default_str();
  app.add_flag("--json", o.json, "print one JSON object on stdout");
  return parse_cli(app, argc, argv);
}

}  // namespace windhover::tools
