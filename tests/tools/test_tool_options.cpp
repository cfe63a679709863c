// The programs' own command-line parsers (tools/*/options.cpp, fuzzed by fuzz_tool_cli): what
// they fill in, and what they say and return for refused command lines, without printing or
// exiting.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "tools/bench/options.hpp"
#include "tools/campaign/options.hpp"
#include "tools/faultproxy/options.hpp"
#include "tools/navlog/options.hpp"
#include "tools/qformat/options.hpp"
#include "tools/replay/options.hpp"
#include "tools/sim/options.hpp"
#include "tools/train/options.hpp"
#include "tools/wcet/options.hpp"

namespace wt = windhover::tools;

namespace {

/// argv of program followed by args (the strings outlive the call).
struct Argv {
  Argv(const char* program, std::vector<std::string> a) : args(std::move(a)) {
    ptrs.push_back(program);
    for (const std::string& s : args) ptrs.push_back(s.c_str());
  }
  [[nodiscard]] int argc() const { return static_cast<int>(ptrs.size()); }
  std::vector<std::string> args;
  std::vector<const char*> ptrs;
};

}  // namespace

TEST(ToolOptions, SimFillsTheScenario) {
  const Argv a("windhover-sim", {"--duration", "2.5", "--trajectory", "circular", "--csv", "f.csv", "--json"});
  wt::SimOptions o;
  const wt::CliParse p = wt::parse_sim_options(a.argc(), a.ptrs.data(), o);
  ASSERT_TRUE(p.run) << p.err;
  EXPECT_TRUE(p.err.empty() && p.out.empty());
  EXPECT_DOUBLE_EQ(o.scenario.duration_s, 2.5);
  EXPECT_EQ(o.csv_path, "f.csv");
  EXPECT_TRUE(o.json);
}

TEST(ToolOptions, ACliErrorIsReturnedNotPrinted) {
  const Argv a("windhover-sim", {"--duration", "nan"});
  wt::SimOptions o;
  const wt::CliParse p = wt::parse_sim_options(a.argc(), a.ptrs.data(), o);
  EXPECT_FALSE(p.run);
  EXPECT_GE(p.exit_code, 100);  // CLI11's codes
  EXPECT_NE(p.err.find("--duration: \"nan\" is not a number"), std::string::npos) << p.err;
  EXPECT_TRUE(p.out.empty());
}

TEST(ToolOptions, NavlogFillsTheShadowSettings) {
  const Argv a("windhover-navlog", {"--sensors", "gnss", "--att-error-deg", "20", "--outage-from", "3", "--outage-s",
                                    "2", "--shadow-gnss-sigma-h", "1.5", "--csv", "n.csv", "--json"});
  wt::NavlogOptions o;
  const wt::CliParse p = wt::parse_navlog_options(a.argc(), a.ptrs.data(), o);
  ASSERT_TRUE(p.run) << p.err;
  EXPECT_TRUE(o.scenario.sensors.gnss.enabled);
  EXPECT_DOUBLE_EQ(o.settings.att_error_deg, 20.0);
  EXPECT_DOUBLE_EQ(o.settings.outage_from_s, 3.0);
  EXPECT_DOUBLE_EQ(o.settings.outage_s, 2.0);
  EXPECT_DOUBLE_EQ(o.settings.gnss_sigma_h_m, 1.5);
  EXPECT_LT(o.settings.gnss_sigma_v_m, 0.0);  // not given: the flight's
  EXPECT_EQ(o.csv_path, "n.csv");
  EXPECT_TRUE(o.json);
}

TEST(ToolOptions, NavlogRefusesIdealSensorsWithExit2) {
  const Argv a("windhover-navlog", {"--duration", "1"});
  wt::NavlogOptions o;
  const wt::CliParse p = wt::parse_navlog_options(a.argc(), a.ptrs.data(), o);
  EXPECT_FALSE(p.run);
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_EQ(p.err, "windhover-navlog: needs --sensors mocap or gnss (ideal flies without the EKF)\n");
  EXPECT_TRUE(p.out.empty());
}

TEST(ToolOptions, HelpGoesToStdoutWithExitZero) {
  const Argv a("windhover-qformat", {"--help"});
  wt::QformatOptions o;
  const wt::CliParse p = wt::parse_qformat_options(a.argc(), a.ptrs.data(), o);
  EXPECT_FALSE(p.run);
  EXPECT_EQ(p.exit_code, 0);
  EXPECT_NE(p.out.find("--check"), std::string::npos);
  EXPECT_TRUE(p.err.empty());
}

TEST(ToolOptions, TrainRefusesAnEmptyWindowWithExit2) {
  const Argv a("windhover-train", {"f.csv", "-o", "w.json", "--from", "10", "--to", "2"});
  wt::TrainOptions o;
  const wt::CliParse p = wt::parse_train_options(a.argc(), a.ptrs.data(), o);
  EXPECT_FALSE(p.run);
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_EQ(p.err, "windhover-train: --to 2 must be later than --from 10 (the window is empty)\n");
}

TEST(ToolOptions, EmptyInputNamesAreRefused) {
  {
    const Argv a("windhover-train", {"", "-o", "w.json"});
    wt::TrainOptions o;
    const wt::CliParse p = wt::parse_train_options(a.argc(), a.ptrs.data(), o);
    EXPECT_FALSE(p.run);
    EXPECT_NE(p.err.find("flights: empty file name"), std::string::npos) << p.err;
  }
  {
    const Argv a("windhover-replay", {""});
    wt::ReplayToolOptions o;
    const wt::CliParse p = wt::parse_replay_options(a.argc(), a.ptrs.data(), o);
    EXPECT_FALSE(p.run);
    EXPECT_EQ(p.exit_code, 105);  // a refused value, as in every program (docs/cli.md)
    EXPECT_NE(p.err.find("TRACE: empty file name"), std::string::npos) << p.err;
  }
}

TEST(ToolOptions, ReplayKeepsWhichScenarioFlagsWereGiven) {
  const Argv a("windhover-replay", {"t.log", "--seed", "7", "--ticks", "snapshot"});
  wt::ReplayToolOptions o;
  const wt::CliParse p = wt::parse_replay_options(a.argc(), a.ptrs.data(), o);
  ASSERT_TRUE(p.run) << p.err;
  EXPECT_TRUE(o.is_given("--seed"));
  EXPECT_FALSE(o.is_given("--trajectory"));
  EXPECT_EQ(o.flags.seed, 7u);
  EXPECT_TRUE(o.flags.options.empty());  // no pointer into the gone CLI::App
  EXPECT_EQ(o.replay.ticks, wt::TickSource::kSnapshot);
}

TEST(ToolOptions, ReplayRefusesTargetCombinations) {
  const Argv a("windhover-replay", {"t.log", "--image", "fw.elf"});
  wt::ReplayToolOptions o;
  const wt::CliParse p = wt::parse_replay_options(a.argc(), a.ptrs.data(), o);
  EXPECT_FALSE(p.run);
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_EQ(p.err, "windhover-replay: --image, --qemu and --tick-timeout need --target cortex-m7 or cortex-m4f\n");
}

TEST(ToolOptions, CampaignRefusesFilesWithExperiments) {
  const Argv a("windhover-campaign", {WINDHOVER_SOURCE_DIR "/tools/scenarios/paper/1-undisturbed.toml",
                                      "--experiments", "undisturbed"});
  wt::CampaignOptions o;
  const wt::CliParse p = wt::parse_campaign_options(a.argc(), a.ptrs.data(), o);
  EXPECT_FALSE(p.run);
  EXPECT_EQ(p.exit_code, 2);
  EXPECT_EQ(p.err, "windhover-campaign: scenario files exclude --experiments/--payload/--wind\n");
}

TEST(ToolOptions, WcetEpisodesAndBudget) {
  {
    const Argv a("windhover-wcet", {"--episodes", "plain,reset"});
    windhover::tools::wcet::WcetOptions o;
    const wt::CliParse p = windhover::tools::wcet::parse_wcet_options(a.argc(), a.ptrs.data(), o);
    ASSERT_TRUE(p.run) << p.err;
    ASSERT_EQ(o.cycle.size(), 2u);
    EXPECT_EQ(o.cycle[1], windhover::tools::wcet::Episode::kReset);
  }
  {
    const Argv a("windhover-wcet", {"--episodes", "plain,,stuck"});
    windhover::tools::wcet::WcetOptions o;
    const wt::CliParse p = windhover::tools::wcet::parse_wcet_options(a.argc(), a.ptrs.data(), o);
    EXPECT_FALSE(p.run);
    EXPECT_EQ(p.err, "windhover-wcet: --episodes: unknown kind '' (plain, stuck, reset)\n");
  }
}

// A sensor profile's stream is plain episodes (stuck and reset act on the snapshot frames):
// the default cycle becomes plain, and asking for the others is refused with the reason.
TEST(ToolOptions, WcetSensorProfilesTakePlainEpisodesOnly) {
  {
    const Argv a("windhover-wcet", {"--sensors", "gnss"});
    windhover::tools::wcet::WcetOptions o;
    const wt::CliParse p = windhover::tools::wcet::parse_wcet_options(a.argc(), a.ptrs.data(), o);
    ASSERT_TRUE(p.run) << p.err;
    EXPECT_EQ(o.scenario.sensors.profile, windhover::sitl::SensorProfile::kGnss);
    ASSERT_EQ(o.cycle.size(), 1u);
    EXPECT_EQ(o.cycle[0], windhover::tools::wcet::Episode::kPlain);
  }
  {
    const Argv a("windhover-wcet", {"--sensors", "mocap", "--episodes", "plain,stuck"});
    windhover::tools::wcet::WcetOptions o;
    const wt::CliParse p = windhover::tools::wcet::parse_wcet_options(a.argc(), a.ptrs.data(), o);
    EXPECT_FALSE(p.run);
    EXPECT_EQ(p.exit_code, 2);
    EXPECT_EQ(p.err, "windhover-wcet: --episodes stuck: acts on the snapshot frames, which --sensors mocap "
                     "does not send (plain only)\n");
  }
  {
    const Argv a("windhover-wcet", {});
    windhover::tools::wcet::WcetOptions o;
    ASSERT_TRUE(windhover::tools::wcet::parse_wcet_options(a.argc(), a.ptrs.data(), o).run);
    EXPECT_EQ(o.cycle.size(), 3u);  // ideal: plain, stuck, reset as before
  }
}

TEST(ToolOptions, QformatRefusesCheckWithUpdateAndEmptyFiles) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--check", "a", "--update", "b"}, std::vector<std::string>{"--check", ""}}) {
    const Argv a("windhover-qformat", args);
    wt::QformatOptions o;
    const wt::CliParse p = wt::parse_qformat_options(a.argc(), a.ptrs.data(), o);
    EXPECT_FALSE(p.run) << args[0];
    EXPECT_NE(p.exit_code, 0);
  }
}

TEST(ToolOptions, CanbenchCountsAreWholeNumbers) {
  // CLI11 alone wrapped "-1" to 2^64-1: --warmup -1 meant round trips without end.
  for (const char* flag : {"--rounds", "--frames", "--warmup"}) {
    const Argv a("windhover-canbench", {flag, "-1"});
    wt::CanbenchOptions o;
    const wt::CliParse p = wt::parse_canbench_options(a.argc(), a.ptrs.data(), o);
    EXPECT_FALSE(p.run) << flag;
    EXPECT_NE(p.err.find("is not a whole number"), std::string::npos) << p.err;
  }
  const Argv a("windhover-canbench", {"--rounds", "5", "--warmup", "0"});
  wt::CanbenchOptions o;
  ASSERT_TRUE(wt::parse_canbench_options(a.argc(), a.ptrs.data(), o).run);
  EXPECT_EQ(o.rounds, 5u);
  EXPECT_EQ(o.warmup, 0u);
}

TEST(ToolOptions, FaultproxyTakesTwoInterfacesFaultsAndASeed) {
  const Argv a("windhover-faultproxy", {"--fc-iface", "vcan0", "--plant-iface", "vcan1", "--fault",
                                        "burst@5-5.5", "--fault", "drop:0.1", "--seed", "42",
                                        "--mode", "realtime", "--idle-exit", "2", "--json"});
  wt::FaultProxyOptions o;
  const wt::CliParse p = wt::parse_faultproxy_options(a.argc(), a.ptrs.data(), o);
  ASSERT_TRUE(p.run) << p.err;
  EXPECT_EQ(o.fc_iface, "vcan0");
  EXPECT_EQ(o.plant_iface, "vcan1");
  ASSERT_EQ(o.faults.size(), 2u);
  EXPECT_EQ(windhover::sitl::to_string(o.faults[0]), "burst@5-5.5");
  EXPECT_EQ(windhover::sitl::to_string(o.faults[1]), "drop:0.1");
  EXPECT_EQ(o.seed, 42u);
  EXPECT_EQ(o.relay_mode(), wt::RelayMode::kRealtime);
  EXPECT_DOUBLE_EQ(o.relay.idle_exit_s, 2.0);
  EXPECT_TRUE(o.json);
}

TEST(ToolOptions, FaultproxyRefusesBadInputOnOneLine) {
  struct Case {
    std::vector<std::string> args;
    const char* says;
  };
  const std::vector<Case> cases = {
      {{"--plant-iface", "vcan1"}, "--fc-iface is required"},
      {{"--fc-iface", "vcan0"}, "--plant-iface is required"},
      {{"--fc-iface", "vcan0", "--plant-iface", "vcan0"}, "both name 'vcan0'"},
      {{"--fc-iface", "", "--plant-iface", "vcan1"}, "--fc-iface: empty interface name"},  // the parser checks names
      {{"--fc-iface", "vcan0", "--plant-iface", "vcan1", "--fault", "drop:2"},
       "--fault: bad fault 'drop:2': probability '2' is not a number in [0, 1]"},
      {{"--fc-iface", "vcan0", "--plant-iface", "vcan1", "--seed", "abc"}, "is not a whole number"},
      {{"--fc-iface", "vcan0", "--plant-iface", "vcan1", "--seed", "-1"}, "is not a whole number"},
      {{"--fc-iface", "vcan0", "--plant-iface", "vcan1", "--idle-exit", "nan"}, "is not a number"},
      {{"--fc-iface", "vcan0", "--plant-iface", "vcan1", "--mode", "fast"}, "--mode"},
      {{"--fc-iface", "vcan0", "--plant-iface", "vcan1", "--iface", "vcan0"}, "--iface"},
  };
  for (const Case& c : cases) {
    const Argv a("windhover-faultproxy", c.args);
    wt::FaultProxyOptions o;
    const wt::CliParse p = wt::parse_faultproxy_options(a.argc(), a.ptrs.data(), o);
    EXPECT_FALSE(p.run) << c.says;
    EXPECT_GT(p.exit_code, 0);
    EXPECT_LT(p.exit_code, 128);
    EXPECT_NE(p.err.find(c.says), std::string::npos) << p.err;
    std::string line = p.err;
    const std::string hint = "Run with --help for more information.\n";
    if (line.size() > hint.size() && line.compare(line.size() - hint.size(), hint.size(), hint) == 0) {
      line.resize(line.size() - hint.size());
    }
    EXPECT_EQ(line.find('\n'), line.size() - 1) << p.err;  // one line
    EXPECT_TRUE(p.out.empty());
  }
  const Argv h("windhover-faultproxy", {"--help"});
  wt::FaultProxyOptions o;
  const wt::CliParse p = wt::parse_faultproxy_options(h.argc(), h.ptrs.data(), o);
  EXPECT_EQ(p.exit_code, 0);
  EXPECT_NE(p.out.find("--plant-iface"), std::string::npos);
  EXPECT_TRUE(p.err.empty());
}
