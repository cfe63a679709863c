// windhover-canbench measures what it claims: every ping answered, percentiles ordered, every
// flood frame received or counted as dropped. (The numbers in docs/socketcan.md come from a
// longer run of the same program.)
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <iostream>

#include "child_process.hpp"

namespace windhover {
namespace {

TEST(CanBench, MeasuresRoundTripsAndThroughputOnTheBus) {
  const auto dir = testing::test_dir("bench");
  const char* e = std::getenv("WINDHOVER_VCAN_IFACE");
  const int rc = testing::run({std::string(WINDHOVER_BIN_DIR) + "/windhover-canbench", "--iface",
                               e != nullptr ? e : "vcan0", "--rounds", "2000", "--frames", "20000", "--json"},
                              dir / "out", dir / "err", std::chrono::seconds(120));
  ASSERT_EQ(rc, 0) << testing::slurp(dir / "err");
  const auto j = nlohmann::json::parse(testing::slurp(dir / "out"));
  testing::Report() << "canbench (short run): " << j.dump() << "\n";
  const auto& lat = j["latency"];
  EXPECT_EQ(lat["rounds"], 2000);
  EXPECT_EQ(lat["lost"], 0);
  EXPECT_GT(lat["rtt_min_us"].get<double>(), 0.0);
  EXPECT_LE(lat["rtt_min_us"].get<double>(), lat["rtt_median_us"].get<double>());
  EXPECT_LE(lat["rtt_median_us"].get<double>(), lat["rtt_p99_us"].get<double>());
  EXPECT_LE(lat["rtt_p99_us"].get<double>(), lat["rtt_max_us"].get<double>());
  const auto& tp = j["throughput"];
  EXPECT_EQ(tp["frames_sent"], 20000);
  // Every frame arrived or the receiver's socket counted it dropped; so were the end markers
  // repeated before the one that was seen.
  EXPECT_EQ(tp["frames_received"].get<std::uint64_t>() + tp["receiver_kernel_drops"].get<std::uint64_t>(),
            20000u + tp["end_markers_sent"].get<std::uint64_t>() - 1);
  EXPECT_GT(tp["received_frames_per_s"].get<double>(), 1000.0);
}

}  // namespace
}  // namespace windhover
