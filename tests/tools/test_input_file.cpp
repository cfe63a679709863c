// The one reader of input files and the output-path check (tools/lib/io/input_file.hpp): regular
// files only, the size limit of each kind, the TOML nesting bound toml++ is kept from, and an
// output refused when it is an input or another output (by device and inode).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/tools/temp_path.hpp"
#include "tools/lib/io/input_file.hpp"

namespace wt = windhover::tools;
namespace fs = std::filesystem;
using wt::test::temp_path;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = temp_path(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

bool nesting_ok(const std::string& text, std::string& error) {
  return wt::check_toml_nesting(text, wt::kMaxTomlDepth, wt::kMaxTomlDottedKeys, error);
}

}  // namespace

TEST(InputFile, DevicesDirectoriesAndMissingFilesAreRefusedByName) {
  std::string text;
  std::string error;
  for (const char* dev : {"/dev/zero", "/dev/urandom", "/dev/null"}) {
    EXPECT_FALSE(wt::read_input_file(dev, wt::InputKind::kScenario, text, error)) << dev;
    EXPECT_EQ(error, std::string(dev) + ": is a device, not a regular file");
  }
  EXPECT_FALSE(wt::read_input_file(fs::temp_directory_path().string(), wt::InputKind::kTrace, text, error));
  EXPECT_NE(error.find(": is a directory"), std::string::npos) << error;
  EXPECT_FALSE(wt::read_input_file("/nonexistent/x.toml", wt::InputKind::kScenario, text, error));
  EXPECT_EQ(error, "/nonexistent/x.toml: cannot open: No such file or directory");
  EXPECT_FALSE(wt::read_input_file("", wt::InputKind::kScenario, text, error));
}

TEST(InputFile, ReadsARegularFileAndRefusesOneOverItsLimit) {
  const fs::path small = write("small.toml", "windhover_scenario = 1\n");
  std::string text;
  std::string error;
  ASSERT_TRUE(wt::read_input_file(small.string(), wt::InputKind::kScenario, text, error)) << error;
  EXPECT_EQ(text, "windhover_scenario = 1\n");
  // A sparse file one byte over the scenario limit: refused from its size, nothing read.
  const fs::path big = temp_path("big.toml");
  { std::ofstream(big, std::ios::binary).put('x'); }
  fs::resize_file(big, wt::input_size_limit(wt::InputKind::kScenario) + 1);
  EXPECT_FALSE(wt::read_input_file(big.string(), wt::InputKind::kScenario, text, error));
  EXPECT_NE(error.find("more than the 1 MiB a scenario file may have"), std::string::npos) << error;
  fs::remove(small);
  fs::remove(big);
}

TEST(InputFile, TomlNestingIsBoundedBeforeTheParser) {
  std::string error;
  EXPECT_TRUE(nesting_ok("a = [[1, 2], [3]]\nb = {c = {d = 1}}\n[x.y.z]\nk = \"[[[[\" # [[[[\n", error)) << error;
  EXPECT_TRUE(nesting_ok("a = {}\nb = [1.5, 2.5, 3.5]\nc = { d = 1, }\n", error)) << error;
  EXPECT_FALSE(nesting_ok("a = " + std::string(40, '[') + std::string(40, ']'), error));
  EXPECT_EQ(error, "1:37: arrays or tables nested too deep");
  std::string dotted = "a";
  for (int i = 0; i < 40; ++i) dotted += ".a";
  EXPECT_FALSE(nesting_ok("x = 1\n" + dotted + " = 1\n", error));
  EXPECT_EQ(error.substr(0, 2), "2:");
  EXPECT_FALSE(nesting_ok("[" + dotted + "]\n", error));
  std::string inline_tables = "a = ";
  for (int i = 0; i < 40; ++i) inline_tables += "{b = ";
  EXPECT_FALSE(nesting_ok(inline_tables + "1", error));
  // Strings are not nesting: a value holding brackets and dots.
  EXPECT_TRUE(nesting_ok("a = '" + std::string(100, '[') + "'\nb = \"\"\"" + dotted + "\"\"\"\n", error)) << error;
}

TEST(InputFile, AnOutputThatIsAnInputOrAnotherOutputIsRefused) {
  const fs::path in = write("in.log", "(0.0) vcan0 100#00\n");
  const fs::path link = temp_path("link.log");
  fs::remove(link);
  fs::create_hard_link(in, link);
  std::string error;
  EXPECT_FALSE(wt::check_output_paths({{"TRACE", in.string()}}, {{"--plant-side", link.string()}}, error));
  EXPECT_NE(error.find("is the same file as TRACE"), std::string::npos) << error;
  const std::string out = temp_path("out.csv").string();
  EXPECT_FALSE(wt::check_output_paths({}, {{"--csv", out}, {"--save-weights", out}}, error));
  EXPECT_NE(error.find("--save-weights " + out + ": is the same file as --csv"), std::string::npos) << error;
  EXPECT_FALSE(wt::check_output_paths({}, {{"--csv", fs::temp_directory_path().string()}}, error));
  EXPECT_NE(error.find("is a directory"), std::string::npos) << error;
  EXPECT_TRUE(wt::check_output_paths({{"TRACE", in.string()}}, {{"--csv", out}, {"--trace", "/dev/null"}}, error))
      << error;
  EXPECT_FALSE(fs::exists(out));  // checked, not created
  fs::remove(in);
  fs::remove(link);
}
