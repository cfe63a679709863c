// tools/lib/pil/realtime_flight.hpp's summarise(): what windhover-pil --realtime reports from
// the per-tick record (on time, late, missed, latency and jitter), on hand-made records.
#include "tools/lib/pil/realtime_flight.hpp"

#include <gtest/gtest.h>

namespace wt = windhover::tools;

namespace {

// A tick whose command left `latency_counts` after its interrupt (40 ns each) and reached the
// host `read_delay_s` later; interrupt n at first + (n - 1) Ts.
wt::RealtimeTick stamped(std::uint32_t n, std::uint32_t latency_counts, double read_delay_s, bool at_plant = true) {
  wt::RealtimeTick t;
  t.stamped = true;
  t.stamps = 1;
  t.command_counts = latency_counts;
  t.dispatch_counts = 25;  // 1 us
  t.arrival_s = 0.010 + (n - 1) * 0.010 + latency_counts / 25e6 + read_delay_s;
  t.at_plant = at_plant;
  t.boundary_s = 0.015 + (n - 1) * 0.010;
  return t;
}

wt::RealtimePilResult record() {
  wt::RealtimePilResult r;
  r.period_s = 0.010;
  r.plant_phase = 0.5;
  r.first_interrupt_s = 0.010;
  for (std::uint32_t n = 1; n <= 10; ++n) r.ticks.push_back(stamped(n, 2500, 0.0));  // 100 us each
  return r;
}

}  // namespace

TEST(RealtimeSummary, AllOnTimeWithoutJitter) {
  const wt::RealtimeSummary s = wt::summarise(record());
  EXPECT_EQ(s.ticks, 10u);
  EXPECT_EQ(s.on_time, 10u);
  EXPECT_EQ(s.late_commands + s.late_at_plant + s.missed + s.repeated + s.late_boundaries, 0u);
  EXPECT_NEAR(s.command_latency_us.min, 100.0, 1e-9);
  EXPECT_NEAR(s.command_latency_us.max, 100.0, 1e-9);
  EXPECT_NEAR(s.dispatch_us.p50, 1.0, 1e-9);
  EXPECT_EQ(s.interval_jitter_us.n, 9u);
  EXPECT_NEAR(s.interval_jitter_us.max, 0.0, 1e-6);
  EXPECT_NEAR(s.drift_us, 0.0, 1e-6);
}

TEST(RealtimeSummary, CountsEachWayATickGoesWrongOnce) {
  wt::RealtimePilResult r = record();
  r.ticks[2] = stamped(3, 250'000, 0.0, /*at_plant=*/false);  // a full period: late in the image and at the plant
  r.ticks[4] = stamped(5, 2500, 0.006, /*at_plant=*/false);   // left in time, reached the host too late
  r.ticks[6] = wt::RealtimeTick{};                            // no command at all
  r.ticks[6].boundary_s = 0.075;
  r.ticks[8].stamps = 2;                                      // stamped twice
  r.ticks[9].boundary_late_s = 0.006;                         // the host ran boundary 10 after interrupt 11
  const wt::RealtimeSummary s = wt::summarise(r);
  EXPECT_EQ(s.late_commands, 1u);
  EXPECT_EQ(s.late_at_plant, 2u);
  EXPECT_EQ(s.missed, 1u);
  EXPECT_EQ(s.repeated, 1u);
  EXPECT_EQ(s.late_boundaries, 1u);
  EXPECT_EQ(s.on_time, 7u);  // 10 - tick 3 - tick 5 - tick 7
  EXPECT_NEAR(s.command_latency_us.max, 10'000.0, 1e-6);
  // Tick 5's late read moves its interrupt estimate 6 ms: two intervals off by 6 ms; the gap
  // at tick 7 breaks the chain (no interval across it): 5 intervals in 1..6, 2 in 8..10.
  EXPECT_EQ(s.interval_jitter_us.n, 7u);
  EXPECT_NEAR(s.interval_jitter_us.max, 6000.0, 1e-3);
}

TEST(RealtimeSummary, DriftIsTheLastInterruptAgainstTheFirstsGrid) {
  wt::RealtimePilResult r = record();
  for (std::size_t i = 0; i < r.ticks.size(); ++i) r.ticks[i].arrival_s += 1e-5 * static_cast<double>(i);  // 10 us per tick
  const wt::RealtimeSummary s = wt::summarise(r);
  EXPECT_NEAR(s.drift_us, 90.0, 1e-6);
  EXPECT_NEAR(s.interval_jitter_us.p50, 10.0, 1e-6);
}
