// The shared flying flags (tools/lib/cli/scenario_cli.hpp): what the fuzz target fuzz_flying_cli
// found, and the messages of refused numbers.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "tools/lib/cli/scenario_cli.hpp"
#include "tools/lib/cli/sensor_gate.hpp"

namespace wt = windhover::tools;

namespace {

// The flags keep pointers to the App's options (to tell given flags from defaults), so the App
// outlives every to_scenario() of them, as in the programs' main(). One App per parse: a parse
// that destroyed its App left to_scenario() reading freed options (AddressSanitizer,
// heap-use-after-free in ScenarioCli.FaultFlagReplacesTheFilesFaults).
std::deque<CLI::App>& apps() {
  static std::deque<CLI::App> all;
  return all;
}

/// Parses args as a flying program does; returns CLI11's message ("" when accepted).
std::string parse(std::vector<std::string> args, wt::ScenarioFlags& flags) {
  CLI::App& app = apps().emplace_back("test");
  wt::add_scenario_flags(app, flags);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// Found by fuzz_flying_cli: CLI::Range admits NaN, and a NaN duration flies forever.
TEST(ScenarioCli, DurationNanIsNotANumber) {
  for (const char* text : {"nan", "NaN", "-nan"}) {
    wt::ScenarioFlags flags;
    const std::string msg = parse({"--duration", text}, flags);
    EXPECT_NE(msg.find("is not a number"), std::string::npos) << text << ": " << msg;
  }
}

TEST(ScenarioCli, PlantScaleNanIsRefused) {
  for (const char* flag : {"--plant-mass-scale", "--plant-inertia-scale", "--plant-thrust-scale",
                           "--plant-drag-scale", "--plant-arm-scale"}) {
    wt::ScenarioFlags flags;
    const std::string msg = parse({flag, "nan"}, flags);
    EXPECT_NE(msg.find("is not a number"), std::string::npos) << flag << ": " << msg;
  }
}

TEST(ScenarioCli, DurationMessagesSayWhatIsWrong) {
  wt::ScenarioFlags flags;
  EXPECT_NE(parse({"--duration", "abc"}, flags).find("\"abc\" is not a number"), std::string::npos);
  EXPECT_NE(parse({"--duration", "5s"}, flags).find("is not a number"), std::string::npos);
  EXPECT_NE(parse({"--duration", ""}, flags).find("is not a number"), std::string::npos);
  EXPECT_NE(parse({"--duration", "-5"}, flags).find("\"-5\" is not in [0.01, 3600]"), std::string::npos);
  EXPECT_NE(parse({"--duration", "inf"}, flags).find("is not in"), std::string::npos);
  EXPECT_NE(parse({"--duration", "1e999"}, flags).find("is not in"), std::string::npos);
}

TEST(ScenarioCli, ValidDurationsStillPass) {
  for (const char* text : {"0.01", "3600", "2.5", "1e1"}) {
    wt::ScenarioFlags flags;
    EXPECT_EQ(parse({"--duration", text, "--plant-mass-scale", "1.5"}, flags), "") << text;
    EXPECT_DOUBLE_EQ(wt::to_scenario(flags).duration_s, std::stod(text));
  }
}

// A scenario file's faults fly unless --fault is given, which replaces them.
TEST(ScenarioCli, FaultFlagReplacesTheFilesFaults) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("windhover-faults-" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream out(file);
    out << "windhover_scenario = 1\nfaults = [\"burst@5-5.2\", \"freeze@6-15\"]\n";
  }
  {
    wt::ScenarioFlags flags;
    ASSERT_EQ(parse({"--scenario", file.string()}, flags), "");
    const wt::Scenario sc = wt::to_scenario(flags);
    ASSERT_EQ(sc.faults.size(), 2u);
    EXPECT_EQ(windhover::sitl::to_string(sc.faults[1]), "freeze@6-15");
  }
  {
    wt::ScenarioFlags flags;
    ASSERT_EQ(parse({"--scenario", file.string(), "--fault", "drop:0.1@0-15"}, flags), "");
    const wt::Scenario sc = wt::to_scenario(flags);
    ASSERT_EQ(sc.faults.size(), 1u);
    EXPECT_EQ(windhover::sitl::to_string(sc.faults[0]), "drop:0.1@0-15");
  }
  {
    wt::ScenarioFlags flags;
    EXPECT_NE(parse({"--fault", "drop:2"}, flags).find("not a number in [0, 1]"), std::string::npos);
  }
  std::filesystem::remove(file);
}

// --seed -1 wrapped to 2^64-1, values above 2^64-1 were clamped and "010" read as octal.
TEST(ScenarioCli, SeedIsAWholeDecimalNumber) {
  wt::ScenarioFlags flags;
  for (const char* text : {"-1", "1e99", "abc", "", "1.5", "0x10", " 1", "+1"}) {
    EXPECT_NE(parse({"--seed", text}, flags).find("is not a whole number"), std::string::npos) << text;
  }
  EXPECT_NE(parse({"--seed", "18446744073709551616"}, flags).find("is not in [0, 18446744073709551615]"),
            std::string::npos);
  ASSERT_EQ(parse({"--seed", "18446744073709551615"}, flags), "");
  EXPECT_EQ(flags.seed, UINT64_MAX);
  ASSERT_EQ(parse({"--seed", "010"}, flags), "");
  EXPECT_EQ(flags.seed, 10u);
  ASSERT_EQ(parse({"--seed", "0"}, flags), "");
  EXPECT_EQ(flags.seed, 0u);
}

// --sensors: ideal flies; the others are refused with the gate's reason until the onboard
// estimator is wired (tools/lib/cli/sensor_gate.hpp), then they select their profile.
TEST(ScenarioCli, SensorsFlagAndTheEstimatorGate) {
  wt::ScenarioFlags ideal;
  EXPECT_EQ(parse({"--sensors", "ideal"}, ideal), "");
  EXPECT_EQ(wt::to_scenario(ideal).sensors.profile, windhover::sitl::SensorProfile::kIdeal);
  EXPECT_FALSE(wt::to_scenario(ideal).sensors.any());
  wt::ScenarioFlags unknown;
  EXPECT_NE(parse({"--sensors", "sonar"}, unknown).find("sonar not in {ideal,mocap,gnss}"), std::string::npos);
  for (const char* p : {"mocap", "gnss"}) {
    wt::ScenarioFlags f;
    const std::string msg = parse({"--sensors", p}, f);
    if (wt::kOnboardEstimatorWired) {
      EXPECT_EQ(msg, "");
      EXPECT_EQ(windhover::sitl::name(wt::to_scenario(f).sensors.profile), p);
    } else {
      EXPECT_NE(msg.find(std::string("sensor profile \"") + p + "\" is refused"), std::string::npos) << msg;
      EXPECT_NE(msg.find("not wired yet"), std::string::npos) << msg;
    }
  }
}

// Programs that do not fly in lockstep with the plant node in process (windhover-fc, -plant)
// keep refusing real sensors, with the reason, and still take ideal.
TEST(ScenarioCli, RealSensorsAreRefusedOutsideTheInProcessFlight) {
  for (const char* p : {"mocap", "gnss"}) {
    wt::ScenarioFlags f;
    f.sensor_flight = wt::SensorFlight::kOther;
    const std::string msg = parse({"--sensors", p}, f);
    EXPECT_NE(msg.find(std::string("sensor profile \"") + p + "\" is refused"), std::string::npos) << msg;
  }
  wt::ScenarioFlags ideal;
  ideal.sensor_flight = wt::SensorFlight::kOther;
  EXPECT_EQ(parse({"--sensors", "ideal"}, ideal), "");
}

// A sensor model's fault is checked against the flight's sensors once every flag is in: refused
// under ideal (the default) and on a profile without its sensor, with the reason; taken with it.
TEST(ScenarioCli, SensorFaultsNeedTheirSensor) {
  {
    wt::ScenarioFlags f;
    const std::string msg = parse({"--fault", "gnss-outage@5-10"}, f);
    EXPECT_NE(msg.find("--fault: fault 'gnss-outage@5-10' acts on a GNSS receiver, which sensor profile "
                       "\"ideal\" does not have"),
              std::string::npos)
        << msg;
  }
  {
    wt::ScenarioFlags f;
    const std::string msg = parse({"--sensors", "mocap", "--fault", "mag-interference:0.3"}, f);
    EXPECT_NE(msg.find("a magnetometer, which sensor profile \"mocap\" does not have"), std::string::npos) << msg;
  }
  {
    wt::ScenarioFlags f;
    const std::string msg = parse({"--sensors", "gnss", "--fault", "freeze@6-15"}, f);
    EXPECT_NE(msg.find("snapshot frames"), std::string::npos) << msg;
  }
  wt::ScenarioFlags ok;
  EXPECT_EQ(parse({"--sensors", "gnss", "--fault", "gnss-outage@5-10", "--fault", "gyro-stuck:z@6-7"}, ok), "");
  const wt::Scenario sc = wt::to_scenario(ok);
  ASSERT_EQ(sc.faults.size(), 2u);
  EXPECT_EQ(sc.faults[0].kind, windhover::sitl::FaultKind::kGnssOutage);
}
