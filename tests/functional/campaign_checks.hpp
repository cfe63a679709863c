// What the closed-loop campaign tests (test_neuro.cpp, test_baselines.cpp) share: seeds 1..n,
// a row by trajectory and estimator, and the stability check of a campaign's rows.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "tools/lib/campaign/campaign.hpp"

namespace windhover::test {

inline constexpr std::size_t kMseZ = 2;
inline constexpr std::size_t kMseT = 3;
inline constexpr std::size_t kMaxT = 7;

inline std::vector<std::uint64_t> seeds(std::uint64_t n) {
  std::vector<std::uint64_t> s;
  for (std::uint64_t i = 1; i <= n; ++i) s.push_back(i);
  return s;
}

inline const tools::CampaignRow& find(const std::vector<tools::CampaignRow>& rows, trajectory::Kind k,
                                      estimation::Mode m) {
  for (const tools::CampaignRow& r : rows) {
    if (r.trajectory == k && r.estimator == m) return r;
  }
  static tools::CampaignRow none;
  ADD_FAILURE() << "row missing";
  return none;
}

/// One row per trajectory, each of `runs` runs, and none diverged: the tracking error always
/// below 6 m (the largest start error is 5.48 m), no non-finite rotor command, no estimator
/// state reset by its protection.
inline void expect_bounded_and_finite(const std::vector<tools::CampaignRow>& rows, std::uint64_t runs) {
  ASSERT_EQ(rows.size(), trajectory::kAllKinds.size());
  for (const tools::CampaignRow& r : rows) {
    const std::string where = std::string(trajectory::name(r.trajectory));
    EXPECT_EQ(r.stats.runs, runs) << where;
    EXPECT_EQ(r.stats.non_finite_commands, 0u) << where;
    EXPECT_EQ(r.stats.estimator_resets, 0u) << where;
    EXPECT_TRUE(std::isfinite(r.stats.max[kMaxT])) << where;
    EXPECT_LT(r.stats.max[kMaxT], 6.0) << where;
  }
}

}  // namespace windhover::test
