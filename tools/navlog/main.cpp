// windhover-navlog: one lockstep flight on real sensors (windhover-sim's flight, the same
// scenario flags) with the onboard EKF held against the plant's truth at every tick, and three
// shadow EKFs fed the same sensor frames off the bus, which do not fly the vehicle (30 deg
// initial attitude error, a 5 s GNSS outage, no delayed horizon): tools/lib/navlog/. --csv
// writes one row per tick; --json one object with the per-tick NEES and the shadows' numbers,
// which tools/scripts/campaign/nav_consistency.py gathers over seeds (docs/estimator.md, "On
// the plant's sensors").
#include <cstdio>
#include <string>

#include "tools/lib/navlog/navlog_flight.hpp"
#include "tools/lib/navlog/navlog_report.hpp"
#include "tools/navlog/options.hpp"

namespace wt = windhover::tools;

int main(int argc, char** argv) {
  wt::NavlogOptions o;
  if (const wt::CliParse p = wt::parse_navlog_options(argc, argv, o); !p.run) return wt::finish(p);
  std::FILE* csv = nullptr;
  if (!o.csv_path.empty()) {
    csv = std::fopen(o.csv_path.c_str(), "w");
    if (csv == nullptr) {
      std::fprintf(stderr, "windhover-navlog: cannot write --csv %s\n", o.csv_path.c_str());
      return 2;
    }
  }
  const wt::navlog::Run run = wt::navlog::fly(o.scenario, o.settings, csv);
  if (csv != nullptr && std::fclose(csv) != 0) {
    std::fprintf(stderr, "windhover-navlog: cannot write --csv %s\n", o.csv_path.c_str());
    return 2;
  }
  wt::navlog::print_report(stdout, o.json, o.scenario, o.settings, run);
  return 0;
}
