#include "tools/faultproxy/options.hpp"

#include <CLI/CLI.hpp>

#include "tools/lib/cli/checks.hpp"
#include "tools/lib/cli/fault_cli.hpp"

namespace windhover::tools {

CliParse parse_faultproxy_options(int argc, const char* const* argv, FaultProxyOptions& o) {
  CLI::App app{"windhover-faultproxy: relays CAN frames between the flight controller's interface "
               "and the plant's (windhover-fc --iface A, windhover-plant --iface B) and injects "
               "seeded faults on the way, in both directions (docs/faults.md). Start windhover-fc, "
               "then the proxy, then windhover-plant; it ends when both sides are quiet for "
               "--idle-exit seconds or on SIGINT/SIGTERM, and prints its summary."};
  std::vector<std::string> faults;
  app.add_option("--fc-iface", o.fc_iface, "SocketCAN interface of the flight controller (e.g. vcan0)")
      ->check(iface_name())
      ->required();
  app.add_option("--plant-iface", o.plant_iface, "SocketCAN interface of the plant (e.g. vcan1)")
      ->check(iface_name())
      ->required();
  app.add_option("--mode", o.mode,
                 "flight time of the fault windows: lockstep (the plant's tick k, k Ts) or realtime "
                 "(the monotonic clock since the plant's first frame); as the fc and plant run")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  add_fault_flag(app, faults, "applied to the frames in both directions");
  app.add_option("--seed", o.seed, "seed of the faults' random streams")
      ->transform(whole_number(0, UINT64_MAX))
      ->capture_default_str();
  app.add_option("--start-timeout", o.relay.start_timeout_s,
                 "give up (exit 1) when no frame arrives on either side within S seconds; 0 waits forever")
      ->check(finite_range(0.0, 86400.0))
      ->capture_default_str();
  app.add_option("--idle-exit", o.relay.idle_exit_s,
                 "after the first frame, exit when both sides are silent for S seconds; 0 never "
                 "(then only SIGINT/SIGTERM end it)")
      ->check(finite_range(0.0, 86400.0))
      ->capture_default_str();
  app.add_flag("--json", o.json, "print the summary as one JSON object on stdout");
  CliParse p = parse_cli(app, argc, argv);
  if (!p.run) return p;
  if (o.fc_iface.empty() || o.plant_iface.empty()) {
    return cli_error(2, "windhover-faultproxy: --fc-iface and --plant-iface need an interface name");
  }
  if (o.fc_iface == o.plant_iface) {
    return cli_error(2, "windhover-faultproxy: --fc-iface and --plant-iface both name '" + o.fc_iface +
                            "'; the proxy relays between two interfaces");
  }
  o.faults = to_fault_specs(faults);
  return p;
}

}  // namespace windhover::tools
