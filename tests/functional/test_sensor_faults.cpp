// The faults of the plant's sensor models flown on real sensors (issue 22; docs/faults.md,
// "Faults of the sensors"): for each kind, through the fault campaign's own flights
// (tools/lib/faults/fault_campaign.hpp, the rows of the documented table, fewer seeds), whether
// the EKF flagged it and when, what the failsafe did, and that no flight diverged silently:
// every flight either tracks within a bound of its fault-free flight, or the failsafe engaged.
#include "tools/lib/faults/fault_campaign.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace windhover::tools {
namespace {

constexpr unsigned kSeeds = 2;

/// One trajectory (the default helical lemniscate), nominal, payload step, 15 s.
FaultTrajectoryResult fly(const std::string& sensors, const std::vector<std::string>& faults) {
  FaultCampaignConfig cfg;
  cfg.trajectories = {"helical-lemniscate"};
  cfg.faults = faults;
  cfg.seeds = kSeeds;
  cfg.sensors = sensors;
  FaultTrajectoryResult out;
  const std::uint64_t bad = run_fault_campaign(cfg, [&](const FaultTrajectoryResult& t) { out = t; });
  EXPECT_EQ(bad, 0u);  // nothing non-finite or out of range left the firmware
  return out;
}

const FaultCaseStats& row(const FaultTrajectoryResult& t, const std::string& fault) {
  for (const FaultCaseStats& c : t.cases) {
    if (c.fault == fault) return c;
  }
  ADD_FAILURE() << "no row " << fault;
  return t.cases.front();
}

double mse_ratio(const FaultTrajectoryResult& t, const FaultCaseStats& c) {
  return (c.mse_t_sum / static_cast<double>(c.runs)) / (t.cases[0].mse_t_sum / static_cast<double>(t.cases[0].runs));
}

}  // namespace

}  // namespace windhover::tools
