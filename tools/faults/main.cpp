// windhover-faults: the fault campaign (tools/lib/faults/fault_campaign.hpp): trajectories ×
// injected faults × seeds in lockstep, each fault case against the fault-free flight, the
// failsafe's engagement and the command audit. docs/faults.md shows its output.
#include <cstdio>

#include "tools/faults/options.hpp"
#include "tools/lib/io/output_file.hpp"
#include "tools/lib/faults/fault_campaign.hpp"

namespace wt = windhover::tools;

int main(int argc, char** argv) {
  wt::FaultsOptions o;
  if (const wt::CliParse p = wt::parse_faults_options(argc, argv, o); !p.run) return wt::finish(p);
  const wt::FaultCampaignConfig cfg{o.trajectories, o.faults, o.seeds, o.estimator, o.payload, o.duration_s,
                                       o.sensors};

  wt::print_fault_campaign(stdout, cfg, o.json);
  return wt::stdout_ok("windhover-faults") ? 0 : 2;
}
