// The shared flying flags (tools/cli/scenario_cli.hpp): what the fuzz target fuzz_flying_cli
// found, and the messages of refused numbers.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tools/cli/scenario_cli.hpp"

namespace wt = windhover::tools;

namespace {

/// Parses args as a flying program does; returns CLI11's message ("" when accepted).
std::string parse(std::vector<std::string> args, wt::ScenarioFlags& flags) {
  CLI::App app{"test"};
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
