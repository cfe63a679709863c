// The tracking-error metrics and the campaign's statistics against hand-made samples: MSE_T is
// the mean Euclidean error (24), MSE_x/y/z mean squared per-axis errors, MAX the maxima; the
// campaign's cells are the mean, sample standard deviation, min and max over seeds.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tools/lib/campaign/campaign.hpp"
#include "tools/lib/runner/metrics.hpp"

namespace windhover::tools {
namespace {

TEST(MetricsAccumulator, MseTIsTheMeanEuclideanErrorAndTheAxesAreMeanSquares) {
  MetricsAccumulator acc;
  // Errors (3, 4, 0) -> |e| 5; (0, 0, -2) -> 2; (1, -2, 2) -> 3.
  acc.add({3.0, 4.0, 20.0}, {0.0, 0.0, 20.0});
  acc.add({1.0, 1.0, 18.0}, {1.0, 1.0, 20.0});
  acc.add({2.0, -2.0, 7.0}, {1.0, 0.0, 5.0});
  const Metrics m = acc.result();
  EXPECT_EQ(m.samples, 3u);
  EXPECT_DOUBLE_EQ(m.mse_t, (5.0 + 2.0 + 3.0) / 3.0);  // not squared
  EXPECT_DOUBLE_EQ(m.mse_x, (9.0 + 0.0 + 1.0) / 3.0);
  EXPECT_DOUBLE_EQ(m.mse_y, (16.0 + 0.0 + 4.0) / 3.0);
  EXPECT_DOUBLE_EQ(m.mse_z, (0.0 + 4.0 + 4.0) / 3.0);
  EXPECT_DOUBLE_EQ(m.max_x, 3.0);
  EXPECT_DOUBLE_EQ(m.max_y, 4.0);
  EXPECT_DOUBLE_EQ(m.max_z, 2.0);  // |-2|
  EXPECT_DOUBLE_EQ(m.max_t, 5.0);
}

TEST(CampaignStatistics, MeanSampleStandardDeviationMinAndMaxOverSeeds) {
  Cells a{}, b{}, c{};
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = 1.0 + static_cast<double>(i);
    b[i] = 2.0 + static_cast<double>(i);
    c[i] = 6.0 + static_cast<double>(i);
  }
  const CellStats s = cell_stats({a, b, c});
  EXPECT_EQ(s.runs, 3u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double off = static_cast<double>(i);
    EXPECT_DOUBLE_EQ(s.mean[i], 3.0 + off);
    // Deviations -2, -1, 3: sum of squares 14, over n - 1 = 2: sd = sqrt(7).
    EXPECT_DOUBLE_EQ(s.sd[i], std::sqrt(7.0));
    EXPECT_DOUBLE_EQ(s.min[i], 1.0 + off);
    EXPECT_DOUBLE_EQ(s.max[i], 6.0 + off);
  }
  const CellStats one = cell_stats({b});
  EXPECT_EQ(one.runs, 1u);
  EXPECT_EQ(one.sd[3], 0.0);  // one seed: no spread
  EXPECT_EQ(one.mean[3], b[3]);
}

}  // namespace
}  // namespace windhover::tools
