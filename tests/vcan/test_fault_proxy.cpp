// End-to-end tier: windhover-faultproxy between windhover-fc on vcan0 and windhover-plant on
// vcan1 (tools/uml/run-in-uml.sh brings up both), in lockstep, against the in-process flight
// (windhover-sim) with the same faults. No wall-clock deadline decides a result: the flights
// are lockstep, and the timeouts below only bound a hang.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "vcan_test_util.hpp"

namespace windhover {
namespace {

using testing::bin;
using testing::read_json;

namespace fs = std::filesystem;
using std::chrono::seconds;
using testing::Child;
using testing::slurp;

struct ProxyFlight {
  int sim_rc = -1, fc_rc = -1, proxy_rc = -1, plant_rc = -1;
  nlohmann::json sim, fc, proxy, plant;
};

// A flight that loses no frame must stay in lockstep: the plant waits up to 10 s for each
// command (its default, 1 s, was once exceeded by a host stall of the fc inside user-mode Linux
// on a loaded machine: "no rotor command for tick 289 within 1000 ms", one tick lost, the
// failsafe a tick early). Flights that lose frames keep the default, which they rely on.
const std::vector<std::string> kNoLossPlantFlags = {"--step-timeout-ms", "10000"};

// fc on vcan0, the proxy between vcan0 and vcan1, the plant on vcan1, in that order, each
// waiting for the one before to say it is ready; and the in-process flight with the same flags.
// plant_extra: more flags for windhover-plant only.
ProxyFlight fly_through_proxy(const fs::path& dir, const std::vector<std::string>& flight,
                              const std::vector<std::string>& faults, const std::string& mode = "lockstep",
                              const std::vector<std::string>& plant_extra = {}) {
  ProxyFlight r;
  std::vector<std::string> sim = {bin("windhover-sim"), "--json"};
  sim.insert(sim.end(), flight.begin(), flight.end());
  for (const std::string& f : faults) sim.insert(sim.end(), {"--fault", f});
  r.sim_rc = testing::run(sim, dir / "sim.json", dir / "sim.err", seconds(120));

  std::vector<std::string> fc = {bin("windhover-fc"), "--iface", "vcan0", "--mode", mode, "--json",
                                 "--start-timeout", "60", "--idle-exit", "1"};
  fc.insert(fc.end(), flight.begin(), flight.end());
  std::vector<std::string> proxy = {bin("windhover-faultproxy"), "--fc-iface", "vcan0", "--plant-iface", "vcan1",
                                    "--mode", mode, "--json", "--idle-exit", "1", "--start-timeout", "60"};
  for (const std::string& f : faults) proxy.insert(proxy.end(), {"--fault", f});
  std::vector<std::string> plant = {bin("windhover-plant"), "--iface", "vcan1", "--mode", mode, "--json",
                                    "--start-timeout", "60"};
  plant.insert(plant.end(), flight.begin(), flight.end());
  plant.insert(plant.end(), plant_extra.begin(), plant_extra.end());
  if (mode == "realtime") {
    fc.insert(fc.end(), {"--rt-priority", "50"});
    plant.insert(plant.end(), {"--rt-priority", "60"});
  }

  Child fc_p(fc, dir / "fc.json", dir / "fc.err");
  if (!fc_p.wait_for_stderr("ready on", seconds(30))) {
    ADD_FAILURE() << "windhover-fc not ready: " << fc_p.err();
    return r;
  }
  Child proxy_p(proxy, dir / "proxy.json", dir / "proxy.err");
  if (!proxy_p.wait_for_stderr("ready,", seconds(30))) {
    ADD_FAILURE() << "windhover-faultproxy not ready: " << proxy_p.err();
    return r;
  }
  Child plant_p(plant, dir / "plant.json", dir / "plant.err");
  r.plant_rc = plant_p.wait(seconds(300));
  r.fc_rc = fc_p.wait(seconds(30));
  r.proxy_rc = proxy_p.wait(seconds(30));
  EXPECT_EQ(r.sim_rc, 0) << slurp(dir / "sim.err");
  EXPECT_EQ(r.plant_rc, 0) << slurp(dir / "plant.err");
  EXPECT_EQ(r.fc_rc, 0) << slurp(dir / "fc.err");
  EXPECT_EQ(r.proxy_rc, 0) << slurp(dir / "proxy.err");
  r.sim = read_json(dir / "sim.json");
  r.fc = read_json(dir / "fc.json");
  r.proxy = read_json(dir / "proxy.json");
  r.plant = read_json(dir / "plant.json");
  return r;
}

std::uint64_t u(const nlohmann::json& j) { return j.get<std::uint64_t>(); }

// What crossed the proxy: every frame the other side sent was read, and the counters add up
// (relayed + still held = offered - dropped + duplicated).
// realtime: the fc runs on after the plant's last tick until its idle exit, and what the proxy
// relays to the plant then reaches nobody.
void expect_consistent(const nlohmann::json& proxy, const nlohmann::json& plant, const nlohmann::json& fc,
                       bool realtime = false) {
  const nlohmann::json& to_fc = proxy["to_flight_controller"];
  const nlohmann::json& to_plant = proxy["to_plant"];
  EXPECT_EQ(u(to_fc["received"]), u(plant["port"]["frames_sent"]));
  EXPECT_EQ(u(to_plant["received"]), u(fc["port"]["frames_sent"]));
  for (const nlohmann::json* d : {&to_fc, &to_plant}) {
    const nlohmann::json& c = (*d)["fault_counters"];
    EXPECT_EQ(u(c["frames"]) + u((*d)["unfaulted"]), u((*d)["received"]));
    EXPECT_EQ(u((*d)["relayed"]) + u((*d)["pending"]),
              u((*d)["received"]) - u(c["dropped"]) + u(c["duplicated"]));
    EXPECT_EQ(u((*d)["send_failures"]), 0u);
  }
  EXPECT_EQ(u(to_fc["relayed"]), u(fc["port"]["frames_received"]));
  // The plant's filters take RawCommand and NodeStatus, not the fc's failsafe status frames.
  // Lockstep: the plant also reads one SIM_TICK_DONE per fc answer, and the fc stepped once per
  // plant tick, on its snapshot or its truth pair.
  if (realtime) {
    EXPECT_GE(u(to_plant["relayed"]), u(plant["port"]["frames_received"]));
    EXPECT_EQ(u(to_plant["tick_done"]), 0u);
  } else {
    // What the plant did not take are the fc's status frames that were relayed (not dropped).
    const std::uint64_t sent_to_plant = u(to_plant["relayed"]) + u(to_plant["tick_done"]);
    EXPECT_GE(sent_to_plant, u(plant["port"]["frames_received"]));
    EXPECT_LE(sent_to_plant, u(plant["port"]["frames_received"]) + u(fc["flight"]["status_frames"]));
    if (u(to_plant["fault_counters"]["dropped"]) == 0) {
      EXPECT_EQ(sent_to_plant, u(plant["port"]["frames_received"]) + u(fc["flight"]["status_frames"]));
    }
    EXPECT_EQ(u(to_plant["tick_done"]), u(plant["lockstep"]["tick_done_frames"]));
    EXPECT_EQ(u(fc["steps"]), u(plant["ticks"]));
  }
  for (const char* k : {"frames", "dropped", "delayed", "duplicated", "reordered", "bitflips", "frozen", "biased"}) {
    EXPECT_EQ(u(proxy["fault_counters"][k]),
              u(to_fc["fault_counters"][k]) + u(to_plant["fault_counters"][k])) << k;
  }
}

TEST(FaultProxy, WithoutFaultsALockstepFlightThroughTheProxyIsTheInProcessFlight) {
  const fs::path dir = testing::test_dir("proxy-clean");
  const ProxyFlight r = fly_through_proxy(dir, {"--duration", "6"}, {}, "lockstep", kNoLossPlantFlags);
  ASSERT_EQ(r.plant_rc, 0);
  testing::Report() << "fault-free lockstep flight through windhover-faultproxy: mse_t " << r.plant["mse_t"]
                    << " max_t " << r.plant["max_t"] << " (in-process " << r.sim["mse_t"] << ", "
                    << r.sim["max_t"] << "); proxy " << r.proxy["to_flight_controller"].dump() << " "
                    << r.proxy["to_plant"].dump() << "\n";
  // Margin zero: the proxy relays every frame unchanged and in order, so the lockstep flight is
  // the in-process one to the last bit.
  EXPECT_EQ(r.plant["mse_t"], r.sim["mse_t"]);
  EXPECT_EQ(r.plant["max_t"], r.sim["max_t"]);
  EXPECT_EQ(r.plant["ticks"], 601);
  EXPECT_EQ(r.plant["lockstep"]["command_timeouts"], 0);
  EXPECT_FALSE(r.fc["failsafe"]["engaged"].get<bool>());
  EXPECT_EQ(r.proxy["exit"], "idle");
  EXPECT_EQ(r.proxy["faults"], nlohmann::json::array());
  EXPECT_EQ(u(r.proxy["to_flight_controller"]["relayed"]), u(r.proxy["to_flight_controller"]["received"]));
  EXPECT_EQ(u(r.proxy["to_plant"]["relayed"]), u(r.proxy["to_plant"]["received"]));
  EXPECT_DOUBLE_EQ(r.proxy["flight_time_s"].get<double>(), 6.0);  // the plant's last tick, 600 Ts
  expect_consistent(r.proxy, r.plant, r.fc);
}

TEST(FaultProxy, FrozenSensorValuesOnTheProxyEngageTheFcsFailsafeAsInProcess) {
  const fs::path dir = testing::test_dir("proxy-freeze");
  const ProxyFlight r = fly_through_proxy(dir, {"--duration", "7.5"}, {"freeze@6-15"}, "lockstep", kNoLossPlantFlags);
  ASSERT_EQ(r.plant_rc, 0);
  testing::Report() << "freeze@6-15 on windhover-faultproxy: fc failsafe " << r.fc["failsafe"]["reason"] << " at "
                    << r.fc["failsafe"]["engaged_at_s"] << " s (in-process " << r.sim["failsafe"]["reason"]
                    << " at " << r.sim["failsafe"]["engaged_at_s"] << " s), mse_t " << r.plant["mse_t"]
                    << " (in-process " << r.sim["mse_t"] << "); proxy "
                    << r.proxy["to_flight_controller"]["fault_counters"].dump() << "\n";
  const nlohmann::json& fs = r.fc["failsafe"];
  ASSERT_TRUE(fs["engaged"].get<bool>()) << fs.dump();
  EXPECT_EQ(fs["reason"], "sensor_frozen");
  const double at = fs["engaged_at_s"].get<double>();
  EXPECT_GE(at, 6.0);
  EXPECT_LE(at, 6.0 + 0.26 + 1e-9);  // the documented bound: sensor timeout + one tick
  // The same tick as the in-process flight with the same fault.
  EXPECT_EQ(fs["engaged_at_s"], r.sim["failsafe"]["engaged_at_s"]);
  EXPECT_EQ(fs["reason"], r.sim["failsafe"]["reason"]);
  EXPECT_EQ(r.plant["lockstep"]["command_timeouts"], 0);  // freeze loses no frame: lockstep holds
  const nlohmann::json& to_fc = r.proxy["to_flight_controller"]["fault_counters"];
  // Ticks 600..750 (6.00 s to the last, 7.50 s) of 8 sensor frames, the first of each ID
  // being the frozen value itself.
  EXPECT_EQ(u(to_fc["frozen"]), 151u * 8u - 8u);
  EXPECT_EQ(u(to_fc["dropped"]), 0u);
  EXPECT_EQ(u(r.proxy["to_plant"]["fault_counters"]["frozen"]), 0u);
  EXPECT_EQ(r.proxy["faults"], nlohmann::json::array({"freeze@6-15"}));
  EXPECT_EQ(r.proxy["seed"], 1);
  expect_consistent(r.proxy, r.plant, r.fc);
}

TEST(FaultProxy, ABurstOnTheProxyInLockstepIsTheInProcessFlight) {
  // 500 ms without frames either way from 5 s: the sensor timeout engages hold, the ESCs stop
  // after 200 ms without commands. The handshake (truth pair, SIM_TICK_DONE) keeps lockstep.
  const fs::path dir = testing::test_dir("proxy-burst-lockstep");
  const ProxyFlight r = fly_through_proxy(dir, {"--duration", "6.5"}, {"burst@5-5.5"});
  ASSERT_EQ(r.plant_rc, 0);
  const nlohmann::json& fs = r.fc["failsafe"];
  testing::Report() << "lockstep burst@5-5.5 on windhover-faultproxy: fc failsafe " << fs["reason"] << " at "
                    << fs["engaged_at_s"] << " s (in-process " << r.sim["failsafe"]["reason"] << " at "
                    << r.sim["failsafe"]["engaged_at_s"] << " s), mse_t " << r.plant["mse_t"] << " max_t "
                    << r.plant["max_t"] << " (in-process " << r.sim["mse_t"] << ", " << r.sim["max_t"]
                    << "), fc truth-only steps " << r.fc["lockstep"]["truth_only_steps"] << ", SIM_TICK_DONE "
                    << r.proxy["to_plant"]["tick_done"] << ", ESC timeouts "
                    << r.plant["esc"]["timeouts"] << "; proxy to fc "
                    << r.proxy["to_flight_controller"]["fault_counters"].dump() << ", to plant "
                    << r.proxy["to_plant"]["fault_counters"].dump() << "\n";
  ASSERT_TRUE(fs["engaged"].get<bool>()) << fs.dump();
  EXPECT_EQ(fs["reason"], "sensor_missing");
  // The expected tick: the burst's first lost tick (5.00 s) plus the failsafe's sensor timeout of
  // 25 ticks (firmware/safety/failsafe.hpp): tick 525, 5.25 s (docs/faults.md); the in-process
  // flight with the same fault engages on that tick too.
  EXPECT_NEAR(fs["engaged_at_s"].get<double>(), 5.25, 1e-9);
  EXPECT_EQ(r.sim["failsafe"]["reason"], "sensor_missing");
  EXPECT_NEAR(r.sim["failsafe"]["engaged_at_s"].get<double>(), 5.25, 1e-9);
  EXPECT_EQ(fs["engaged_at_s"], r.sim["failsafe"]["engaged_at_s"]);
  EXPECT_EQ(r.plant["mse_t"], r.sim["mse_t"]);
  EXPECT_EQ(r.plant["max_t"], r.sim["max_t"]);
  EXPECT_EQ(r.plant["lockstep"]["command_timeouts"], 0);  // no wall-clock wait decided anything
  EXPECT_EQ(r.plant["esc"]["timeouts"], 1);
  // Ticks 500..549 lost, and the first snapshot after the gap is refused as out of sequence.
  EXPECT_EQ(u(r.fc["lockstep"]["truth_only_steps"]), 51u);
  EXPECT_EQ(u(r.proxy["to_flight_controller"]["fault_counters"]["dropped"]), 50u * 8u);
  EXPECT_EQ(u(r.proxy["to_plant"]["fault_counters"]["dropped"]) >= 50u, true);
  expect_consistent(r.proxy, r.plant, r.fc);
}

TEST(FaultProxy, SigtermEndsAProxyThatWouldWaitForeverWithItsSummary) {
  const fs::path dir = testing::test_dir("proxy-sigterm");
  Child proxy({bin("windhover-faultproxy"), "--fc-iface", "vcan0", "--plant-iface", "vcan1", "--idle-exit", "0",
               "--fault", "drop:0.5", "--seed", "9", "--json"},
              dir / "proxy.json", dir / "proxy.err");
  ASSERT_TRUE(proxy.wait_for_stderr("ready,", seconds(30))) << proxy.err();
  proxy.signal(SIGTERM);
  EXPECT_EQ(proxy.wait(seconds(30)), 0) << proxy.err();
  const nlohmann::json j = read_json(dir / "proxy.json");
  EXPECT_EQ(j["exit"], "signal");
  EXPECT_EQ(j["seed"], 9);
  EXPECT_EQ(j["faults"], nlohmann::json::array({"drop:0.5"}));
  EXPECT_EQ(j["to_flight_controller"]["relayed"], 0);
}

// No real-time flight through the proxy here: three processes in real time under user-mode
// Linux did not fly reliably on the development machine (docs/faults.md, "Real time through the
// proxy"), so such a test could only pass by luck. The proxy's real-time clock, windows and
// delays are tested on simulated clocks (tests/tools/canproc/test_fault_relay.cpp).

}  // namespace
}  // namespace windhover
