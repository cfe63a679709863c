#include "tools/navlog/options.hpp"

#include <CLI/CLI.hpp>

#include "tools/lib/cli/scenario_cli.hpp"

namespace windhover::tools {

CliParse parse_navlog_options(int argc, const char* const* argv, NavlogOptions& o) {
  CLI::App cli{"windhover-navlog: one lockstep flight on real sensors (--sensors mocap|gnss) with the "
               "onboard EKF against the plant's truth every tick, and shadow EKFs on the same frames "
               "(30 deg initial attitude error, a 5 s GNSS outage, no delay compensation)."};
  ScenarioFlags flags;
  add_scenario_flags(cli, flags);
  navlog::Settings& s = o.settings;
  cli.add_option("--csv", o.csv_path, "write one row per tick to FILE");
  cli.add_flag("--json", o.json, "print one JSON object on stdout (the flight's summary, NEES, shadows)");
  cli.add_option("--att-error-deg", s.att_error_deg, "the att30 shadow's initial attitude error [deg]")
      ->check(CLI::Range(1.0, 90.0));
  cli.add_option("--outage-from", s.outage_from_s, "the outage shadow's GNSS outage start [s]")->check(CLI::Range(0.0, 1e4));
  cli.add_option("--outage-s", s.outage_s, "the outage's length [s]")->check(CLI::Range(0.1, 1e4));
  cli.add_option("--shadow-gnss-sigma-h", s.gnss_sigma_h_m,
                 "the GNSS horizontal position sigma the shadows assume [m] (default: the flight's)")
      ->check(CLI::Range(0.01, 100.0));
  cli.add_option("--shadow-gnss-sigma-v", s.gnss_sigma_v_m,
                 "the GNSS vertical position sigma the shadows assume [m] (default: the flight's)")
      ->check(CLI::Range(0.01, 100.0));
  CliParse p = parse_cli(cli, argc, argv);
  if (!p.run) return p;
  o.scenario = to_scenario(flags);
  if (!o.scenario.sensors.any()) {
    return cli_error(2, "windhover-navlog: needs --sensors mocap or gnss (ideal flies without the EKF)");
  }
  return p;
}

}  // namespace windhover::tools
