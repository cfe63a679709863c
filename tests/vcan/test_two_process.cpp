// End-to-end tier: windhover-fc and windhover-plant as separate processes on vcan0, against
// the in-process reference (windhover-sim), candump and python-can. Runs where vcan0 is up
// (tools/uml/run-in-uml.sh boots user-mode Linux for it); without vcan0 these tests fail.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "vcan_test_util.hpp"
#include "firmware/can/dronecan.hpp"
#include "firmware/control/period.hpp"
#include "hal/socketcan/socketcan_port.hpp"
#include "sitl/esc.hpp"
#include "tools/lib/canproc/bus_setup.hpp"
#include "tools/lib/io/candump_log.hpp"

namespace windhover {
namespace {

using testing::iface;
using testing::bin;
using testing::read_json;

namespace fs = std::filesystem;
using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::Child;
using testing::slurp;

std::vector<tools::CandumpRecord> read_log(const fs::path& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in.good()) << "cannot read " << p;
  tools::CandumpReader reader(in);
  std::vector<tools::CandumpRecord> out;
  tools::CandumpRecord r;
  tools::CandumpError err;
  for (;;) {
    const auto res = reader.next(r, err);
    if (res == tools::CandumpReader::Result::kEof) break;
    if (res == tools::CandumpReader::Result::kError) {
      ADD_FAILURE() << p << ": " << err.to_string();
      continue;
    }
    out.push_back(r);
  }
  return out;
}

bool is_raw_command(const hal::CanFrame& f) {
  can::dronecan::RawCommand cmd;
  can::dronecan::TransferInfo info;
  return can::dronecan::decode_raw_command(f, cmd, info) == can::dronecan::Status::kOk;
}

std::vector<hal::CanFrame> raw_commands(const std::vector<tools::CandumpRecord>& log) {
  std::vector<hal::CanFrame> out;
  for (const auto& r : log) {
    if (is_raw_command(r.frame)) out.push_back(r.frame);
  }
  return out;
}

// Receivers registered on the interface (/proc/net/can/rcvlist_*): tells when candump, which
// prints nothing when it is ready, has bound its socket.
std::size_t receivers_on(const std::string& name) {
  std::size_t n = 0;
  for (const char* list : {"/proc/net/can/rcvlist_all", "/proc/net/can/rcvlist_fil",
                           "/proc/net/can/rcvlist_sff", "/proc/net/can/rcvlist_eff"}) {
    std::istringstream in(slurp(list));
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream words(line);
      std::string first;
      words >> first;
      if (first == name) ++n;
    }
  }
  return n;
}

std::vector<std::string> fc_cmd(const fs::path& dir, const std::string& mode,
                                std::vector<std::string> extra = {}) {
  std::vector<std::string> v = {bin("windhover-fc"), "--iface", iface(), "--mode", mode, "--json",
                                "--start-timeout", "60", "--idle-exit", "1"};
  if (mode == "realtime") v.insert(v.end(), {"--rt-priority", "50"});
  (void)dir;
  v.insert(v.end(), extra.begin(), extra.end());
  return v;
}

std::vector<std::string> plant_cmd(const std::string& mode, std::vector<std::string> extra = {}) {
  std::vector<std::string> v = {bin("windhover-plant"), "--iface", iface(), "--mode", mode, "--json",
                                "--start-timeout", "60"};
  if (mode == "realtime") v.insert(v.end(), {"--rt-priority", "60"});
  v.insert(v.end(), extra.begin(), extra.end());
  return v;
}

// Watches the bus from the test: "mid-flight" is a number of rotor commands seen, not a time,
// because a lockstep flight's speed depends on the machine.
/// Counts frames of one kind on the bus from its own socket, so a test waits for what the
/// processes did (commands sent, snapshots published), not for an amount of wall-clock time.
class FrameCounter {
 public:
  enum class Kind { kRawCommand, kSnapshot };  ///< snapshot: its closing frame 0x107
  explicit FrameCounter(Kind kind = Kind::kRawCommand) : kind_(kind) {
    hal::socketcan::Options o;
    o.iface = iface();
    if (kind == Kind::kRawCommand) o.filters = tools::plant_filters(false);
    auto r = hal::socketcan::SocketCanPort::open(o);
    EXPECT_NE(r.port, nullptr) << r.error;
    port_ = std::move(r.port);
  }
  /// Waits until n frames have been seen in all; false on timeout (the timeout only bounds a
  /// hang: no result depends on it).
  bool wait_for(std::uint64_t n, milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (port_ && seen_ < n) {
      drain();
      if (seen_ >= n || std::chrono::steady_clock::now() >= until) break;
      port_->wait_readable(10'000);
    }
    return seen_ >= n;
  }
  /// Takes what has arrived; the count so far.
  std::uint64_t drain() {
    hal::ReceivedFrame rf;
    while (port_ && port_->receive(rf)) seen_ += counts(rf.frame) ? 1u : 0u;
    return seen_;
  }

 private:
  [[nodiscard]] bool counts(const hal::CanFrame& f) const {
    if (kind_ == Kind::kRawCommand) return is_raw_command(f);
    return !f.extended && !f.error && f.id == 0x107;
  }
  Kind kind_;
  std::unique_ptr<hal::socketcan::SocketCanPort> port_;
  std::uint64_t seen_ = 0;
};
using CommandCounter = FrameCounter;

// ---- One lockstep flight of the default scenario, recorded three ways ----------------------

struct LockstepRun {
  fs::path dir;
  int sim_rc = -1, fc_rc = -1, plant_rc = -1, candump_rc = -1;
  fs::path candump_log;
  double wall_s = 0.0;
};

class LockstepFlight : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    run_ = new LockstepRun;
    LockstepRun& r = *run_;
    r.dir = testing::test_dir("lockstep", /*suite_wide=*/true);
    r.sim_rc = testing::run({bin("windhover-sim"), "--trace", (r.dir / "sim.log").string(), "--json"},
                            r.dir / "sim.json", r.dir / "sim.err", seconds(120));

    const std::size_t before = receivers_on(iface());
    // -r: a receive buffer for a whole burst; candump reads one frame per system call and
    // otherwise falls behind the flight inside UML (run-in-uml.sh raises rmem_max for it).
    Child candump({"candump", "-l", "-r", "8388608", iface()}, r.dir / "candump.out",
                  r.dir / "candump.err", r.dir);
    const auto until = std::chrono::steady_clock::now() + seconds(20);
    while (receivers_on(iface()) <= before && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(milliseconds(5));
    }
    Child fc(fc_cmd(r.dir, "lockstep", {"--log", (r.dir / "fc.log").string()}), r.dir / "fc.json",
             r.dir / "fc.err");
    if (!fc.wait_for_stderr("ready on", seconds(30))) return;
    const auto t0 = std::chrono::steady_clock::now();
    Child plant(plant_cmd("lockstep", {"--log", (r.dir / "plant.log").string()}),
                r.dir / "plant.json", r.dir / "plant.err");
    r.plant_rc = plant.wait(seconds(300));
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.fc_rc = fc.wait(seconds(30));
    candump.signal(SIGINT);
    r.candump_rc = candump.wait(seconds(10));
    for (const auto& e : fs::directory_iterator(r.dir)) {
      if (e.path().filename().string().rfind("candump-", 0) == 0) r.candump_log = e.path();
    }
  }
  static void TearDownTestSuite() {
    delete run_;
    run_ = nullptr;
  }
  void SetUp() override {
    const LockstepRun& r = *run_;
    ASSERT_EQ(r.sim_rc, 0) << slurp(r.dir / "sim.err");
    ASSERT_EQ(r.plant_rc, 0) << slurp(r.dir / "plant.err");
    ASSERT_EQ(r.fc_rc, 0) << slurp(r.dir / "fc.err");
  }
  static LockstepRun* run_;
};
LockstepRun* LockstepFlight::run_ = nullptr;

TEST_F(LockstepFlight, RotorCommandFramesAreByteIdenticalToTheInProcessRun) {
  const LockstepRun& r = *run_;
  const auto sim = read_log(r.dir / "sim.log");
  const auto plant = read_log(r.dir / "plant.log");
  const nlohmann::json pj = read_json(r.dir / "plant.json");
  const nlohmann::json sj = read_json(r.dir / "sim.json");
  testing::Report() << "lockstep flight over " << iface() << ": " << r.wall_s << " s wall, "
            << plant.size() << " frames\n";

  const auto sim_cmds = raw_commands(sim);
  const auto bus_cmds = raw_commands(plant);
  ASSERT_EQ(sim_cmds.size(), 1500u);
  // The fc also answers the last snapshot, which the in-process run never asks for; the
  // plant waits for that answer (lockstep.final_answers) but no integration follows it.
  ASSERT_EQ(pj["lockstep"]["final_answers"], 1);
  ASSERT_EQ(bus_cmds.size(), sim_cmds.size() + 1);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < sim_cmds.size(); ++i) {
    const auto a = tools::format_candump_frame(sim_cmds[i]);
    const auto b = tools::format_candump_frame(bus_cmds[i]);
    ASSERT_TRUE(a && b);
    if (*a != *b && differing++ < 5) ADD_FAILURE() << "command " << i << ": " << *b << " vs " << *a;
  }
  EXPECT_EQ(differing, 0u);

  // Not only the commands: with the fc up before the plant (no repeated first snapshot),
  // every frame of the in-process trace is on the bus with the same bytes, in the same order.
  // One exception to the order: the fc sends NodeStatus right after a RawCommand, and the
  // plant, woken by that command, may publish its next snapshot first. So the heartbeats are
  // compared as their own sequence.
  ASSERT_EQ(pj["lockstep"]["preflight_publishes"], 1);
  const auto split = [](const std::vector<tools::CandumpRecord>& log) {
    std::pair<std::vector<hal::CanFrame>, std::vector<hal::CanFrame>> out;
    for (const auto& rec : log) {
      can::dronecan::NodeStatus ns;
      can::dronecan::TransferInfo info;
      const bool heartbeat =
          can::dronecan::decode_node_status(rec.frame, ns, info) == can::dronecan::Status::kOk;
      (heartbeat ? out.second : out.first).push_back(rec.frame);
    }
    return out;
  };
  const auto [sim_frames, sim_heartbeats] = split(sim);
  const auto [bus_frames, bus_heartbeats] = split(plant);
  ASSERT_EQ(bus_frames.size(), sim_frames.size() + 1);  // + the final answer
  for (std::size_t i = 0; i < sim_frames.size(); ++i) {
    ASSERT_EQ(bus_frames[i], sim_frames[i]) << "frame " << i << " of " << sim_frames.size();
  }
  ASSERT_EQ(sim_heartbeats.size(), 15u);  // NodeStatus at t = 0, 1, ..., 14 s
  ASSERT_EQ(bus_heartbeats.size(), 16u);  // + t = 15 s, sent with the final answer
  for (std::size_t i = 0; i < sim_heartbeats.size(); ++i) {
    EXPECT_EQ(bus_heartbeats[i], sim_heartbeats[i]) << "NodeStatus " << i;
  }
  EXPECT_EQ(pj["lockstep"]["command_timeouts"], 0);
  // Same physics, same firmware config: the plant's metrics equal windhover-sim's to the bit.
  for (const char* k : {"samples", "mse_x", "mse_y", "mse_z", "mse_t", "max_x", "max_y", "max_z", "max_t"}) {
    EXPECT_EQ(pj[k], sj[k]) << k;
  }
  EXPECT_EQ(pj["counters"]["esc_commands"], sj["counters"]["esc_commands"]);
  EXPECT_EQ(pj["trajectory"], sj["trajectory"]);
}

TEST_F(LockstepFlight, CandumpTheProcessLogsAndPythonCanAgreeFrameForFrame) {
  const LockstepRun& r = *run_;
  ASSERT_EQ(r.candump_rc, 0) << slurp(r.dir / "candump.err");
  ASSERT_FALSE(r.candump_log.empty()) << "candump -l wrote no candump-*.log in " << r.dir;
  const auto cd = read_log(r.candump_log);
  const auto fc = read_log(r.dir / "fc.log");
  const auto plant = read_log(r.dir / "plant.log");
  ASSERT_GT(cd.size(), 16000u);  // 1501 ticks x (8 sensor + 2 truth + 1 command) + heartbeats
  const auto first_difference = [&](const std::vector<tools::CandumpRecord>& other) {
    std::size_t i = 0;
    while (i < cd.size() && i < other.size() && other[i].timestamp_us == cd[i].timestamp_us &&
           other[i].frame == cd[i].frame) {
      ++i;
    }
    return i;
  };
  ASSERT_EQ(fc.size(), cd.size()) << "first difference at frame " << first_difference(fc)
                                  << slurp(r.dir / "candump.err");
  ASSERT_EQ(plant.size(), cd.size()) << "first difference at frame " << first_difference(plant);
  for (std::size_t i = 0; i < cd.size(); ++i) {
    // Each frame was stamped once by the kernel; all three sockets report that stamp.
    ASSERT_EQ(fc[i].timestamp_us, cd[i].timestamp_us) << "fc frame " << i;
    ASSERT_EQ(fc[i].frame, cd[i].frame) << "fc frame " << i;
    ASSERT_EQ(plant[i].timestamp_us, cd[i].timestamp_us) << "plant frame " << i;
    ASSERT_EQ(plant[i].frame, cd[i].frame) << "plant frame " << i;
    ASSERT_EQ(cd[i].iface, iface());
  }
  // Even the text is the same: the writer formats as candump -l does.
  EXPECT_EQ(slurp(r.dir / "fc.log"), slurp(r.candump_log));
  EXPECT_EQ(slurp(r.dir / "plant.log"), slurp(r.candump_log));
  const nlohmann::json fj = read_json(r.dir / "fc.json");
  EXPECT_EQ(fj["log_lines"], cd.size());
  EXPECT_EQ(fj["steps"], 1501);
  EXPECT_EQ(fj["exit"], "idle");
  EXPECT_EQ(fj["flight"]["rejected_frames"], 0);
  EXPECT_EQ(fj["port"]["kernel_drops"], 0);

  // python-can reads all three logs to the same frames, and to the frames our reader sees.
  const fs::path canon = r.dir / "python_can.txt";
  const int rc = testing::run({"/usr/bin/python3", std::string(WINDHOVER_SOURCE_DIR) + "/tests/vcan/check_logs.py",
                               canon.string(), r.candump_log.string(), (r.dir / "fc.log").string(),
                               (r.dir / "plant.log").string()},
                              r.dir / "py.out", r.dir / "py.err", seconds(120));
  ASSERT_EQ(rc, 0) << slurp(r.dir / "py.out") << slurp(r.dir / "py.err");
  testing::Report() << slurp(r.dir / "py.out");
  std::istringstream py(slurp(canon));
  std::string line;
  std::size_t i = 0;
  for (; std::getline(py, line); ++i) {
    ASSERT_LT(i, cd.size());
    const hal::CanFrame& f = cd[i].frame;
    std::ostringstream ours;
    ours << cd[i].timestamp_us << ' ' << f.id << ' ' << int(f.extended) << ' ' << int(f.remote) << ' '
         << int(f.error) << ' ' << int(f.len);
    std::string data = tools::format_candump_frame(f).value_or("");
    data = data.substr(data.find('#') + 1);
    if (!data.empty()) ours << ' ' << data;
    ASSERT_EQ(line, ours.str()) << "frame " << i;
  }
  EXPECT_EQ(i, cd.size());
}

// ---- Start order, kills, real time ---------------------------------------------------------

TEST(TwoProcess, PlantStartedFirstWaitsForTheFcAndTheCommandsStillMatch) {
  const fs::path dir = testing::test_dir("start-order");
  ASSERT_EQ(testing::run({bin("windhover-sim"), "--duration", "2", "--trace", (dir / "sim.log").string()},
                         dir / "sim.out", dir / "sim.err", seconds(60)),
            0);
  FrameCounter snapshots(FrameCounter::Kind::kSnapshot);
  Child plant(plant_cmd("lockstep", {"--duration", "2", "--log", (dir / "plant.log").string()}),
              dir / "plant.json", dir / "plant.err");
  // With no fc on the bus the plant repeats its first snapshot: start the fc after three.
  ASSERT_TRUE(snapshots.wait_for(3, seconds(60))) << plant.err();
  ASSERT_TRUE(plant.running());
  Child fc(fc_cmd(dir, "lockstep"), dir / "fc.json", dir / "fc.err");
  ASSERT_EQ(plant.wait(seconds(120)), 0) << plant.err();
  ASSERT_EQ(fc.wait(seconds(30)), 0) << fc.err();
  const nlohmann::json pj = read_json(dir / "plant.json");
  EXPECT_GT(pj["lockstep"]["preflight_publishes"].get<int>(), 1);
  const auto sim_cmds = raw_commands(read_log(dir / "sim.log"));
  const auto bus_cmds = raw_commands(read_log(dir / "plant.log"));
  ASSERT_EQ(sim_cmds.size(), 200u);
  ASSERT_EQ(bus_cmds.size(), 201u);
  for (std::size_t i = 0; i < sim_cmds.size(); ++i) ASSERT_EQ(bus_cmds[i], sim_cmds[i]) << i;
}

// The same with the heaviest firmware path (the neural estimators training online) and the
// stochastic wind: the scenario flags reach both processes and the result is still exact.
TEST(TwoProcess, NeuroEstimatorsInAWindStepGiveTheSameCommandsAsInProcess) {
  const fs::path dir = testing::test_dir("neuro");
  const std::vector<std::string> flags = {"--estimator", "neuro", "--wind", "step", "--seed", "7",
                                          "--duration", "5"};
  std::vector<std::string> sim = {bin("windhover-sim"), "--trace", (dir / "sim.log").string(), "--json"};
  sim.insert(sim.end(), flags.begin(), flags.end());
  ASSERT_EQ(testing::run(sim, dir / "sim.json", dir / "sim.err", seconds(60)), 0) << slurp(dir / "sim.err");
  Child fc(fc_cmd(dir, "lockstep", flags), dir / "fc.json", dir / "fc.err");
  ASSERT_TRUE(fc.wait_for_stderr("ready on", seconds(30))) << fc.err();
  std::vector<std::string> extra = flags;
  extra.insert(extra.end(), {"--log", (dir / "plant.log").string()});
  Child plant(plant_cmd("lockstep", extra), dir / "plant.json", dir / "plant.err");
  ASSERT_EQ(plant.wait(seconds(120)), 0) << plant.err();
  ASSERT_EQ(fc.wait(seconds(30)), 0) << fc.err();
  const auto sim_cmds = raw_commands(read_log(dir / "sim.log"));
  const auto bus_cmds = raw_commands(read_log(dir / "plant.log"));
  ASSERT_EQ(sim_cmds.size(), 500u);
  ASSERT_EQ(bus_cmds.size(), 501u);
  for (std::size_t i = 0; i < sim_cmds.size(); ++i) ASSERT_EQ(bus_cmds[i], sim_cmds[i]) << "command " << i;
  const nlohmann::json pj = read_json(dir / "plant.json");
  const nlohmann::json sj = read_json(dir / "sim.json");
  EXPECT_EQ(pj["estimator"], "neuro");
  EXPECT_EQ(pj["wind"], "step");
  EXPECT_EQ(pj["mse_t"], sj["mse_t"]);
  EXPECT_EQ(pj["max_t"], sj["max_t"]);
}

// Real sensors (issue 22): the plant publishes the gnss profile's DroneCAN messages, the fc flies
// on its EKF, the truth pair closes each lockstep tick and the fc's SIM_TICK_DONE answers it
// (fc_driver.hpp); the payload step's commands and metrics should be windhover-sim's, bit for
// bit, as they are on the in-memory bus (tests/tools/canproc). Disabled: over vcan inside UML
// the fc's commands part from windhover-sim's at a tick that differs from run to run (command
// 35 in one run, 235 in another), while every sensor frame the fc received up to that tick is
// the in-process one (compared frame by frame with the fc's --log); the fc misses 2-3 IMU
// intervals there. Not found yet; windhover-fc/-plant refuse real sensors until it passes
// (sensor_gate.hpp; both programs' flags need --sensors opened again to run it).
TEST(TwoProcess, DISABLED_RealSensorsGnssPayloadStepGivesTheSameCommandsAsInProcess) {
  const fs::path dir = testing::test_dir("real-sensors");
  const std::vector<std::string> flags = {"--sensors", "gnss", "--duration", "6"};
  std::vector<std::string> sim = {bin("windhover-sim"), "--trace", (dir / "sim.log").string(), "--json"};
  sim.insert(sim.end(), flags.begin(), flags.end());
  ASSERT_EQ(testing::run(sim, dir / "sim.json", dir / "sim.err", seconds(60)), 0) << slurp(dir / "sim.err");
  Child fc(fc_cmd(dir, "lockstep", flags), dir / "fc.json", dir / "fc.err");
  ASSERT_TRUE(fc.wait_for_stderr("ready on", seconds(30))) << fc.err();
  std::vector<std::string> extra = flags;
  extra.insert(extra.end(), {"--log", (dir / "plant.log").string()});
  Child plant(plant_cmd("lockstep", extra), dir / "plant.json", dir / "plant.err");
  ASSERT_EQ(plant.wait(seconds(120)), 0) << plant.err();
  ASSERT_EQ(fc.wait(seconds(30)), 0) << fc.err();
  const auto sim_cmds = raw_commands(read_log(dir / "sim.log"));
  const auto bus_cmds = raw_commands(read_log(dir / "plant.log"));
  ASSERT_EQ(sim_cmds.size(), 599u);  // ticks 1..599: tick 0 has no IMU interval
  ASSERT_EQ(bus_cmds.size(), 600u);  // and the answer to the last sample
  for (std::size_t i = 0; i < sim_cmds.size(); ++i) ASSERT_EQ(bus_cmds[i], sim_cmds[i]) << "command " << i;
  const nlohmann::json pj = read_json(dir / "plant.json");
  const nlohmann::json sj = read_json(dir / "sim.json");
  EXPECT_EQ(pj["mse_t"], sj["mse_t"]);
  EXPECT_EQ(pj["max_t"], sj["max_t"]);
  EXPECT_EQ(pj["lockstep"]["command_timeouts"], 0);
}

// Pre-trained weights reach the firmware process as they reach the in-process run.
TEST(TwoProcess, FcStartsFromPretrainedWeightsLikeTheInProcessRun) {
  const fs::path dir = testing::test_dir("weights");
  const std::string w = (dir / "w.json").string();
  const std::vector<std::string> flags = {"--estimator", "neuro", "--duration", "3"};
  const auto sim = [&](std::vector<std::string> extra, const std::string& name) {
    std::vector<std::string> v = {bin("windhover-sim"), "--estimator", "neuro"};
    if (std::find(extra.begin(), extra.end(), "--duration") == extra.end()) {
      v.insert(v.end(), {"--duration", "3"});
    }
    v.insert(v.end(), extra.begin(), extra.end());
    return testing::run(v, dir / (name + ".out"), dir / (name + ".err"), seconds(60));
  };
  // A 6 s flight: the networks collect for 2 s, then train, before they can be saved.
  ASSERT_EQ(sim({"--save-weights", w, "--duration", "6"}, "train"), 0) << slurp(dir / "train.err");
  ASSERT_EQ(sim({"--weights", w, "--trace", (dir / "sim.log").string()}, "sim"), 0) << slurp(dir / "sim.err");
  std::vector<std::string> fc_extra = flags;
  fc_extra.insert(fc_extra.end(), {"--weights", w});
  Child fc(fc_cmd(dir, "lockstep", fc_extra), dir / "fc.json", dir / "fc.err");
  ASSERT_TRUE(fc.wait_for_stderr("ready on", seconds(30))) << fc.err();
  std::vector<std::string> plant_extra = flags;
  plant_extra.insert(plant_extra.end(), {"--log", (dir / "plant.log").string()});
  Child plant(plant_cmd("lockstep", plant_extra), dir / "plant.json", dir / "plant.err");
  ASSERT_EQ(plant.wait(seconds(120)), 0) << plant.err();
  ASSERT_EQ(fc.wait(seconds(30)), 0) << fc.err();
  const auto sim_cmds = raw_commands(read_log(dir / "sim.log"));
  const auto bus_cmds = raw_commands(read_log(dir / "plant.log"));
  ASSERT_EQ(sim_cmds.size(), 300u);
  ASSERT_EQ(bus_cmds.size(), 301u);
  for (std::size_t i = 0; i < sim_cmds.size(); ++i) ASSERT_EQ(bus_cmds[i], sim_cmds[i]) << "command " << i;
  // And the weights make a difference, so the comparison could fail: a cold start differs.
  ASSERT_EQ(sim({"--trace", (dir / "cold.log").string()}, "cold"), 0);
  EXPECT_NE(raw_commands(read_log(dir / "cold.log")), sim_cmds);
  // A bad weights file is refused before the bus is touched.
  std::ofstream(dir / "bad.json") << "{ not json";
  std::vector<std::string> bad = {bin("windhover-fc"), "--iface", iface(), "--estimator", "neuro",
                                  "--weights", (dir / "bad.json").string()};
  EXPECT_EQ(testing::run(bad, dir / "bad.out", dir / "bad.err", seconds(30)), 2);
  EXPECT_NE(slurp(dir / "bad.err").find("windhover-fc: --weights"), std::string::npos) << slurp(dir / "bad.err");
}

TEST(TwoProcess, KillingTheFcInLockstepStopsTheMotorsAfterTheEscTimeoutInSimulatedTime) {
  const fs::path dir = testing::test_dir("kill-lockstep");
  CommandCounter counter;
  Child fc(fc_cmd(dir, "lockstep"), dir / "fc.json", dir / "fc.err");
  ASSERT_TRUE(fc.wait_for_stderr("ready on", seconds(30))) << fc.err();
  Child plant(plant_cmd("lockstep", {"--duration", "6", "--step-timeout-ms", "300"}),
              dir / "plant.json", dir / "plant.err");
  ASSERT_TRUE(counter.wait_for(100, seconds(60))) << plant.err();  // a second of flight
  fc.signal(SIGKILL);
  EXPECT_EQ(fc.wait(seconds(10)), 128 + SIGKILL);
  ASSERT_EQ(plant.wait(seconds(120)), 0) << plant.err();
  const nlohmann::json j = read_json(dir / "plant.json");
  testing::Report() << "lockstep kill: " << j["esc"].dump() << " " << j["lockstep"].dump() << "\n";
  EXPECT_EQ(j["outcome"], "flown");
  EXPECT_EQ(j["ticks"], 601);  // the plant flew on to the end without the fc
  const auto commands = j["counters"]["esc_commands"].get<std::uint64_t>();
  EXPECT_GE(commands, 100u);
  EXPECT_LT(commands, 590u);
  EXPECT_EQ(j["lockstep"]["command_timeouts"], 1);
  EXPECT_EQ(j["esc"]["timeouts"], 1);
  EXPECT_TRUE(j["esc"]["timed_out_at_end"].get<bool>());
  // Simulated time: the last command came in tick n-1 (stamped t_{n-1}); the ESCs stop at the
  // first tick whose age reaches 200 ms, i.e. exactly 20 ticks later.
  EXPECT_EQ(j["esc"]["stop_after_last_command_us"], sitl::kEscTimeout_us);
  EXPECT_EQ(j["esc"]["stopped_at_tick"].get<std::uint64_t>(), commands - 1 + 20);
  for (const auto& w : j["esc"]["final_rotor_speeds_radps"]) EXPECT_EQ(w.get<double>(), 0.0);
}

TEST(TwoProcess, KillingTheFcInRealtimeStopsTheMotorsWithinTheEscTimeout) {
  const fs::path dir = testing::test_dir("kill-realtime");
  CommandCounter counter;
  Child fc(fc_cmd(dir, "realtime"), dir / "fc.json", dir / "fc.err");
  ASSERT_TRUE(fc.wait_for_stderr("ready on", seconds(30))) << fc.err();
  Child plant(plant_cmd("realtime", {"--duration", "3"}), dir / "plant.json", dir / "plant.err");
  ASSERT_TRUE(counter.wait_for(150, seconds(30))) << plant.err();  // 1.5 s into the 3 s flight
  ASSERT_TRUE(plant.running());
  const std::uint64_t kill_us = hal::socketcan::monotonic_now_us();
  fc.signal(SIGKILL);
  EXPECT_EQ(fc.wait(seconds(10)), 128 + SIGKILL);
  ASSERT_EQ(plant.wait(seconds(60)), 0) << plant.err();
  const nlohmann::json j = read_json(dir / "plant.json");
  const auto& esc = j["esc"];
  const auto last_cmd = esc["last_command_us"].get<std::uint64_t>();
  const auto stopped = esc["motors_stopped_us"].get<std::uint64_t>();
  const auto after_cmd = esc["stop_after_last_command_us"].get<std::uint64_t>();
  const auto window_late = j["realtime"]["command_window"]["worst_lateness_us"].get<std::uint64_t>();
  testing::Report() << "realtime kill: motors stopped " << after_cmd << " us after the last command, "
            << static_cast<std::int64_t>(stopped - kill_us) << " us after SIGKILL (ESC timeout "
            << sitl::kEscTimeout_us << " us, tick 10000 us, worst window lateness " << window_late
            << " us)\n";
  EXPECT_EQ(j["outcome"], "flown");
  EXPECT_EQ(j["ticks"], 301);
  EXPECT_EQ(esc["clock"], "monotonic");
  EXPECT_EQ(esc["timeouts"], 1);
  EXPECT_TRUE(esc["timed_out_at_end"].get<bool>());
  // It flew before the kill and not after: the plant applied every command the fc sent before
  // it died (counted on the bus), and fewer than the flight's 300.
  EXPECT_GE(j["counters"]["esc_commands"].get<int>(), 150);
  EXPECT_EQ(j["counters"]["esc_commands"].get<std::uint64_t>(), counter.drain());
  EXPECT_LT(j["counters"]["esc_commands"].get<int>(), 300);
  EXPECT_LE(last_cmd, kill_us);
  EXPECT_GT(stopped, kill_us);
  // The ESCs check once per 10 ms tick: they stop at the first tick whose command age is
  // >= 200 ms, so within one tick (plus that tick's own lateness) past the timeout.
  EXPECT_GE(after_cmd, sitl::kEscTimeout_us);
  EXPECT_LE(after_cmd, sitl::kEscTimeout_us + 10'000 + window_late);
  EXPECT_LE(stopped - kill_us, after_cmd);
  for (const auto& w : esc["final_rotor_speeds_radps"]) EXPECT_EQ(w.get<double>(), 0.0);
}

TEST(TwoProcess, RealtimeModeFliesTheDefaultScenarioFor15Seconds) {
  const fs::path dir = testing::test_dir("realtime");
  // The same flight in lockstep, in process: the reference the real-time flight is held to.
  ASSERT_EQ(testing::run({bin("windhover-sim"), "--json"}, dir / "sim.json", dir / "sim.err", seconds(120)), 0);
  const nlohmann::json lockstep = read_json(dir / "sim.json");
  Child fc(fc_cmd(dir, "realtime"), dir / "fc.json", dir / "fc.err");
  ASSERT_TRUE(fc.wait_for_stderr("ready on", seconds(30))) << fc.err();
  Child plant(plant_cmd("realtime"), dir / "plant.json", dir / "plant.err");
  ASSERT_EQ(plant.wait(seconds(120)), 0) << plant.err();
  ASSERT_EQ(fc.wait(seconds(30)), 0) << fc.err();
  const nlohmann::json p = read_json(dir / "plant.json");
  const nlohmann::json f = read_json(dir / "fc.json");
  const auto& frt = f["realtime"];
  const auto& prt = p["realtime"];
  testing::Report() << "realtime 15 s flight on " << iface() << ":\n"
            << "  fc: " << frt["late_ticks"] << " late ticks (> " << frt["late_threshold_us"]
            << " us) of " << frt["ticks"] << ", worst lateness " << frt["worst_lateness_us"]
            << " us, median " << frt["median_lateness_us"] << " us, p99 " << frt["p99_lateness_us"]
            << " us, overruns " << frt["overruns"] << "\n"
            << "  plant: publish " << prt["publish"].dump() << "\n"
            << "  plant: command window " << prt["command_window"].dump() << ", stale ticks "
            << prt["stale_ticks"] << "\n"
            << "  tracking: mse_t " << p["mse_t"] << " max_t " << p["max_t"] << " (lockstep "
            << lockstep["mse_t"] << ", " << lockstep["max_t"] << "), fc ticks fresh "
            << f["failsafe"]["ticks"]["fresh"] << " late " << f["failsafe"]["ticks"]["late"]
            << " predicted " << f["failsafe"]["ticks"]["predicted"] << "\n";
  ::testing::Test::RecordProperty("fc_late_ticks", frt["late_ticks"].get<int>());
  ::testing::Test::RecordProperty("fc_worst_lateness_us", frt["worst_lateness_us"].get<int>());
  ::testing::Test::RecordProperty("plant_late_ticks", prt["publish"]["late_ticks"].get<int>());
  ::testing::Test::RecordProperty("plant_worst_lateness_us", prt["publish"]["worst_lateness_us"].get<int>());
  EXPECT_EQ(p["outcome"], "flown");
  EXPECT_EQ(p["ticks"], 1501);
  EXPECT_EQ(p["duration_s"], 15.0);
  EXPECT_GE(f["steps"].get<int>(), 1500);
  EXPECT_EQ(f["flight"]["rejected_frames"], 0);
  // The ESCs time out only if the fc went silent for 200 ms: never, unless one of its ticks woke
  // that late (a host stall, reported above).
  if (frt["worst_lateness_us"].get<std::uint64_t>() + 2 * control::kTs_us < sitl::kEscTimeout_us) {
    EXPECT_EQ(p["esc"]["timeouts"], 0);
  }
  // Late commands are applied a tick late; most ticks must still get theirs in time. (The bound
  // was a fifth until a run of the suite beside the rest of CTest at -j2 had 316; on the same
  // machine idle, 219 and 241; in earlier sessions 14-161.)
  EXPECT_LT(prt["stale_ticks"].get<double>(), 0.4 * 1500);
  // Tracking within 25 % of the lockstep flight. Under user-mode Linux on a loaded host a
  // scheduling stall holds the fc for tens of milliseconds (worst lateness up to 133 ms, up to
  // 161 stale ticks of 1500 seen); the tick guard predicts such ticks from the last state and
  // holds the integrators (docs/failsafe.md), which keeps the flight on the lockstep path.
  // Ten runs in one UML boot at load average 6-7 (docs/failsafe.md, "Real-time flights"):
  // max_t 9.25-9.66 m and mse_t 3.08-3.23 against lockstep 9.21 and 3.19 (p99 lateness is
  // counted up to 100 ms). Before the guard, three runs gave max_t 9.24-22.46 and one diverged
  // (133 m).
  const double margin = 1.25;
  EXPECT_LE(p["max_t"].get<double>(), margin * lockstep["max_t"].get<double>());
  EXPECT_LE(p["mse_t"].get<double>(), margin * lockstep["mse_t"].get<double>());
  // The failsafe must not engage during the flight. After the plant's last snapshot (15 s) the fc
  // runs on until its idle exit and loses its sensors: the hold then engages one sensor timeout
  // later, as it should.
  const nlohmann::json& fs = f["failsafe"];
  if (fs["engaged"].get<bool>()) {
    EXPECT_GE(fs["engaged_at_s"].get<double>(), 15.0) << fs.dump();
    EXPECT_EQ(fs["reason"], "sensor_missing") << fs.dump();
  }
}

// An error frame is the controller speaking: on one interface both processes share it, so a
// bus-off stops both from transmitting until the restart, and both say so as it happens.
TEST(TwoProcess, BusOffDuringAFlightIsReportedAndTheFlightRecoversAfterTheRestart) {
  const fs::path dir = testing::test_dir("bus-off");
  hal::socketcan::Options o;
  o.iface = iface();
  o.filters = {{0x7FF, 0x7FF, false}};  // the injector only writes
  auto opened = hal::socketcan::SocketCanPort::open(o);
  ASSERT_NE(opened.port, nullptr) << opened.error;
  Child fc(fc_cmd(dir, "lockstep"), dir / "fc.json", dir / "fc.err");
  ASSERT_TRUE(fc.wait_for_stderr("ready on", seconds(30))) << fc.err();
  CommandCounter counter;
  Child plant(plant_cmd("lockstep", {"--duration", "6", "--step-timeout-ms", "300"}),
              dir / "plant.json", dir / "plant.err");
  ASSERT_TRUE(counter.wait_for(100, seconds(60))) << plant.err();
  hal::CanFrame err;
  err.error = true;
  err.len = 8;
  err.id = hal::socketcan::kErrBusOff;
  ASSERT_EQ(opened.port->send(err), hal::SendStatus::kOk);
  // Nobody can send now: the plant's wait for a command times out and it says so.
  ASSERT_TRUE(plant.wait_for_stderr("flight controller lost", seconds(30))) << plant.err();
  err.id = hal::socketcan::kErrRestarted;
  ASSERT_EQ(opened.port->send(err), hal::SendStatus::kOk);
  ASSERT_EQ(plant.wait(seconds(120)), 0) << plant.err();
  ASSERT_EQ(fc.wait(seconds(30)), 0) << fc.err();
  const nlohmann::json p = read_json(dir / "plant.json");
  const nlohmann::json f = read_json(dir / "fc.json");
  for (const nlohmann::json* j : {&p, &f}) {
    EXPECT_EQ((*j)["port"]["bus_off_events"], 1) << (*j)["program"];
    EXPECT_EQ((*j)["port"]["restarts"], 1) << (*j)["program"];
    EXPECT_EQ((*j)["port"]["error_frames"], 2) << (*j)["program"];
    EXPECT_FALSE((*j)["port"]["bus_off"].get<bool>()) << (*j)["program"];
  }
  for (const std::string& e : {plant.err(), fc.err()}) {
    EXPECT_NE(e.find("vcan0 is bus-off"), std::string::npos) << e;
    EXPECT_NE(e.find("restarted after bus-off"), std::string::npos) << e;
  }
  EXPECT_GT(p["counters"]["send_failures"].get<int>(), 0);  // snapshots refused while bus-off
  EXPECT_GT(p["port"]["send_refused_bus_off"].get<int>(), 0);
  EXPECT_EQ(p["lockstep"]["command_timeouts"], 1);
  EXPECT_EQ(p["lockstep"]["fc_returns"], 1);  // commands came back after the restart
  EXPECT_EQ(p["outcome"], "flown");
  EXPECT_EQ(p["ticks"], 601);
  EXPECT_GT(f["steps"].get<int>(), 100);
}

TEST(TwoProcess, EachProgramGivesUpOnAMissingPeerWithAClearError) {
  const fs::path dir = testing::test_dir("no-peer");
  EXPECT_EQ(testing::run({bin("windhover-fc"), "--iface", iface(), "--start-timeout", "0.3"},
                         dir / "fc.out", dir / "fc.err", seconds(30)),
            1);
  EXPECT_NE(slurp(dir / "fc.err").find("no sensor snapshot on " + iface() + " within 0.3 s"),
            std::string::npos)
      << slurp(dir / "fc.err");
  for (const char* mode : {"lockstep", "realtime"}) {
    EXPECT_EQ(testing::run({bin("windhover-plant"), "--iface", iface(), "--mode", mode,
                            "--start-timeout", "0.3", "--json"},
                           dir / "plant.out", dir / "plant.err", seconds(30)),
              1)
        << mode;
    EXPECT_NE(slurp(dir / "plant.err").find("no flight controller answered"), std::string::npos)
        << slurp(dir / "plant.err");
    EXPECT_EQ(read_json(dir / "plant.out")["outcome"], "no_flight_controller") << mode;
  }
}

TEST(TwoProcess, ProgramsRefuseAMissingInterfaceWithAClearError) {
  const fs::path dir = testing::test_dir("missing-iface");
  for (const char* prog : {"windhover-fc", "windhover-plant"}) {
    const int rc = testing::run({bin(prog), "--iface", "whnope0"}, dir / "out", dir / "err", seconds(30));
    EXPECT_EQ(rc, 2) << prog;
    const std::string err = slurp(dir / "err");
    EXPECT_NE(err.find(std::string(prog) + ": CAN interface 'whnope0' does not exist"), std::string::npos)
        << err;
  }
}

}  // namespace
}  // namespace windhover
