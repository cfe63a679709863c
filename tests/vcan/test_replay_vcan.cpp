// Replay on vcan: can-utils' canplayer plays the plant's side of a recorded flight (a
// windhover-sim --trace, header line included) into a live windhover-fc in lockstep mode, at
// the trace's own timing (real time, 10 ms a tick); the fc's rotor commands must be the
// recorded ones, byte for byte. Runs where vcan0 is up (tools/uml/run-in-uml.sh).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "vcan_test_util.hpp"
#include "firmware/can/dronecan.hpp"
#include "tools/lib/io/candump_log.hpp"
#include "tools/lib/replay/replay.hpp"
#include "tools/lib/io/trace_header.hpp"

namespace windhover {
namespace {

using testing::iface;
using testing::bin;

namespace fs = std::filesystem;
using std::chrono::seconds;
using testing::Child;
using testing::slurp;

bool is_fc_output(const hal::CanFrame& f, std::uint8_t node) {
  can::dronecan::RawCommand cmd;
  can::dronecan::NodeStatus ns;
  can::dronecan::TransferInfo info;
  if (can::dronecan::decode_raw_command(f, cmd, info) == can::dronecan::Status::kOk) return info.source_node == node;
  return can::dronecan::decode_node_status(f, ns, info) == can::dronecan::Status::kOk && info.source_node == node;
}
std::vector<std::string> raw_commands(const tools::TraceFile& t) {
  std::vector<std::string> out;
  for (const auto& r : t.records) {
    can::dronecan::RawCommand cmd;
    can::dronecan::TransferInfo info;
    if (can::dronecan::decode_raw_command(r.rec.frame, cmd, info) == can::dronecan::Status::kOk) {
      out.push_back(*tools::format_candump_frame(r.rec.frame));
    }
  }
  return out;
}

void canplayer_flight(const std::string& estimator) {
  const fs::path dir = testing::test_dir("canplayer_" + estimator);
  // 1. The recorded flight.
  const fs::path sim_log = dir / "sim.log";
  ASSERT_EQ(testing::run({bin("windhover-sim"), "--payload", "step", "--estimator", estimator, "--duration", "3",
                          "--trace", sim_log.string(), "--json"},
                         dir / "sim.json", dir / "sim.err", seconds(120)),
            0)
      << slurp(dir / "sim.err");
  tools::TraceFile sim;
  std::string error;
  ASSERT_TRUE(tools::read_trace_file(sim_log.string(), sim, error)) << error;
  ASSERT_EQ(sim.error_count, 0u);
  // 2. Its plant side (windhover-replay --plant-side): the fc's own frames removed, the header
  // kept as the first line, which canplayer must skip.
  const fs::path plant_log = dir / "plant-side.log";
  ASSERT_EQ(testing::run({bin("windhover-replay"), "--plant-side", plant_log.string(), sim_log.string()},
                         dir / "split.out", dir / "split.err", seconds(60)),
            0)
      << slurp(dir / "split.err");
  {
    tools::TraceFile side;
    ASSERT_TRUE(tools::read_trace_file(plant_log.string(), side, error)) << error;
    ASSERT_EQ(side.error_count, 0u);
    ASSERT_EQ(side.comments, sim.comments);
    ASSERT_EQ(slurp(plant_log).rfind("# windhover-trace ", 0), 0u) << "the header is the first line";
    std::size_t own = 0;
    for (const auto& r : sim.records) own += is_fc_output(r.rec.frame, 10) ? 1u : 0u;
    ASSERT_EQ(own, 300u + 3u) << "300 RawCommands, NodeStatus at 0, 1, 2 s";
    ASSERT_EQ(side.records.size(), sim.records.size() - own);
    for (const auto& r : side.records) ASSERT_FALSE(is_fc_output(r.rec.frame, 10));
  }
  // 3. windhover-fc with the scenario the header names.
  tools::ScenarioFlags flags;
  bool found = false;
  ASSERT_TRUE(tools::read_trace_header(sim.comments, flags, found, error)) << error;
  ASSERT_TRUE(found);
  EXPECT_EQ(flags.estimator, estimator);
  const fs::path fc_log = dir / "fc.log";
  Child fc({bin("windhover-fc"), "--iface", iface(), "--mode", "lockstep", "--json", "--start-timeout", "60",
            "--idle-exit", "1", "--trajectory", flags.trajectory, "--estimator", flags.estimator, "--esc",
            flags.esc, "--seed", std::to_string(flags.seed), "--log", fc_log.string()},
           dir / "fc.json", dir / "fc.err");
  ASSERT_TRUE(fc.wait_for_stderr("ready on", seconds(30))) << fc.err();
  // 4. canplayer at the trace's timing (the log's interface vcan0 mapped onto the test's).
  const auto t0 = std::chrono::steady_clock::now();
  const int player_rc = testing::run({"canplayer", "-I", plant_log.string(), iface() + "=vcan0"},
                                     dir / "canplayer.out", dir / "canplayer.err", seconds(120));
  const double play_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(player_rc, 0) << slurp(dir / "canplayer.err");
  ASSERT_EQ(fc.wait(seconds(30)), 0) << fc.err();
  // 5. The commands the fc sent are the recorded ones.
  tools::TraceFile live;
  ASSERT_TRUE(tools::read_trace_file(fc_log.string(), live, error)) << error;
  ASSERT_EQ(live.error_count, 0u);
  const auto want = raw_commands(sim);
  const auto got = raw_commands(live);
  ASSERT_EQ(want.size(), 300u);
  // The fc also answers the final snapshot, which the in-process run never commands.
  ASSERT_EQ(got.size(), want.size() + 1) << slurp(dir / "fc.json");
  std::size_t differing = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    if (got[i] != want[i] && differing++ < 5) ADD_FAILURE() << "command " << i << ": " << got[i] << " vs " << want[i];
  }
  EXPECT_EQ(differing, 0u);
  const nlohmann::json fj = nlohmann::json::parse(slurp(dir / "fc.json"));
  EXPECT_EQ(fj["steps"], 301);
  EXPECT_EQ(fj["flight"]["rejected_frames"], 0);
  EXPECT_EQ(fj["flight"]["missed_snapshots"], 0);
  EXPECT_EQ(fj["lockstep"]["truth_grace_expired"], 0);
  // 6. And compared the same way as offline: the fc's log (kernel timestamps, not on the 10 ms
  // grid, so ticks by snapshot) replays through the flight task with every command equal.
  ASSERT_EQ(testing::run({bin("windhover-replay"), "--ticks", "snapshot", "--json", "--trajectory", flags.trajectory,
                          "--estimator", flags.estimator, "--esc", flags.esc, "--seed", std::to_string(flags.seed),
                          fc_log.string()},
                         dir / "replay.json", dir / "replay.err", seconds(60)),
            0)
      << slurp(dir / "replay.json") << slurp(dir / "replay.err");
  const nlohmann::json rj = nlohmann::json::parse(slurp(dir / "replay.json"));
  EXPECT_EQ(rj["compared"], 301);
  EXPECT_EQ(rj["equal"], 301);
  EXPECT_EQ(rj["anomalies"]["refused"], 0);
  testing::Report() << "canplayer -> windhover-fc (" << estimator << ", lockstep): " << got.size() - 1
                    << " of " << want.size() << " recorded RawCommands reproduced, " << differing
                    << " differing; canplayer " << play_s << " s for a 3 s trace\n";
}

TEST(Replay, CanplayerDrivesTheFlightControllerNominal) { canplayer_flight("nominal"); }
TEST(Replay, CanplayerDrivesTheFlightControllerNeuro) { canplayer_flight("neuro"); }

}  // namespace
}  // namespace windhover
