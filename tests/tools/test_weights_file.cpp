// The estimator weights file: exact round trip, and every malformed file refused with a message
// that names the problem, leaving the caller's weights as they were.
#include "tools/lib/io/weights_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "tests/tools/temp_path.hpp"

namespace windhover::tools {
namespace {

EstimatorWeights sample_weights() {
  EstimatorWeights w;
  for (int i = 0; i < estimation::EstimatorNet::kParams; ++i) {
    // Values that do not print exactly in few digits, of several magnitudes and signs.
    w.mass(i) = std::sin(0.37 * i) * std::pow(10.0, (i % 7) - 3);
    w.dist_x(i) = 1.0 / (i + 3.0);
    w.dist_y(i) = -std::exp(-0.1 * i) + 1e-17 * i;
  }
  w.provenance = nlohmann::json{{"tool", "test"}}.dump();
  return w;
}

nlohmann::json sample_doc() {
  nlohmann::json doc;
  std::string error;
  EXPECT_TRUE(weights_to_json(sample_weights(), doc, error)) << error;
  return doc;
}

void expect_same(const EstimatorWeights& a, const EstimatorWeights& b) {
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.dist_x, b.dist_x);
  EXPECT_EQ(a.dist_y, b.dist_y);
}

TEST(WeightsFile, RoundTripThroughAFileIsBitExact) {
  const EstimatorWeights w = sample_weights();
  const auto path = test::temp_path("roundtrip.json");
  std::string error;
  ASSERT_TRUE(write_weights_file(path.string(), w, error)) << error;
  EstimatorWeights back;
  ASSERT_TRUE(read_weights_file(path.string(), back, error)) << error;
  std::filesystem::remove(path);
  expect_same(w, back);
  EXPECT_EQ(nlohmann::json::parse(back.provenance).value("tool", ""), "test");
}

TEST(WeightsFile, RoundTripThroughAnEstimatorBank) {
  estimation::EstimatorBank bank;
  const EstimatorWeights w = sample_weights();
  std::string error;
  EXPECT_FALSE(bank.mass().ready());
  ASSERT_TRUE(apply_weights(w, bank, error)) << error;
  EXPECT_TRUE(bank.mass().ready());
  EXPECT_TRUE(bank.dist_x().ready());
  EXPECT_TRUE(bank.dist_y().ready());
  expect_same(weights_of(bank), w);
}

TEST(WeightsFile, NonFiniteWeightsAreNeitherWrittenNorLoadedIntoABank) {
  EstimatorWeights w = sample_weights();
  w.dist_y(5) = std::numeric_limits<double>::quiet_NaN();
  nlohmann::json doc;
  std::string error;
  EXPECT_FALSE(weights_to_json(w, doc, error));
  EXPECT_NE(error.find("dist_y"), std::string::npos) << error;
  const auto path = test::temp_path("nan.json");
  EXPECT_FALSE(write_weights_file(path.string(), w, error));
  EXPECT_FALSE(std::filesystem::exists(path));

  estimation::EstimatorBank bank;
  EXPECT_FALSE(apply_weights(w, bank, error));
  EXPECT_FALSE(bank.mass().ready());  // all three or none
}

struct Malformed {
  const char* name;
  void (*mutate)(nlohmann::json&);
  const char* message;  ///< expected substring of the error
};

// clang-format off
const Malformed kMalformed[] = {
  {"not_an_object", [](nlohmann::json& d) { d = nlohmann::json::array(); }, "the document is array, expected an object"},
  {"format_missing", [](nlohmann::json& d) { d.erase("format"); }, "format is missing"},
  {"format_wrong", [](nlohmann::json& d) { d["format"] = "something-else"; }, "format is \"something-else\""},
  {"version_missing", [](nlohmann::json& d) { d.erase("format_version"); }, "format_version is missing"},
  {"version_newer", [](nlohmann::json& d) { d["format_version"] = 2; }, "format_version is 2, this build needs 1"},
  {"version_not_integer", [](nlohmann::json& d) { d["format_version"] = "1"; }, "format_version is string, expected an integer"},
  {"version_fractional", [](nlohmann::json& d) { d["format_version"] = 1.5; }, "format_version is number, expected an integer"},
  {"trained_for_missing", [](nlohmann::json& d) { d.erase("trained_for"); }, "trained_for is missing"},
  {"layout_other", [](nlohmann::json& d) { d["trained_for"]["input_layout_version"] = 7; }, "trained_for.input_layout_version is 7, this build needs 1"},
  {"hidden_units_other", [](nlohmann::json& d) { d["trained_for"]["hidden_units"] = 10; }, "trained_for.hidden_units is 10, this build needs 20"},
  {"inputs_other", [](nlohmann::json& d) { d["trained_for"]["inputs"] = 5; }, "trained_for.inputs is 5, this build needs 4"},
  {"params_other", [](nlohmann::json& d) { d["trained_for"]["params"] = 61; }, "trained_for.params is 61, this build needs 121"},
  {"networks_missing", [](nlohmann::json& d) { d.erase("networks"); }, "networks is missing"},
  {"network_missing", [](nlohmann::json& d) { d["networks"].erase("dist_x"); }, "networks.dist_x is missing"},
  {"network_not_array", [](nlohmann::json& d) { d["networks"]["mass"] = 3; }, "networks.mass is number, expected an array"},
  {"too_few", [](nlohmann::json& d) { d["networks"]["dist_y"].erase(120); }, "networks.dist_y has 120 values, expected 121"},
  {"too_many", [](nlohmann::json& d) { d["networks"]["mass"].push_back(0.0); }, "networks.mass has 122 values, expected 121"},
  {"null_value", [](nlohmann::json& d) { d["networks"]["dist_x"][17] = nullptr; }, "networks.dist_x[17] is null: not a finite number"},
  {"string_value", [](nlohmann::json& d) { d["networks"]["mass"][0] = "0.5"; }, "networks.mass[0] is string, expected a number"},
};
// clang-format on

TEST(WeightsFile, EveryMalformedDocumentIsRefusedWithItsMessageAndNothingChanges) {
  for (const Malformed& m : kMalformed) {
    SCOPED_TRACE(m.name);
    nlohmann::json doc = sample_doc();
    m.mutate(doc);
    EstimatorWeights out;
    out.mass.setConstant(42.0);
    std::string error;
    EXPECT_FALSE(weights_from_json(doc, out, error));
    EXPECT_NE(error.find(m.message), std::string::npos) << "error was: " << error;
    EXPECT_TRUE((out.mass.array() == 42.0).all());
    EXPECT_TRUE((out.dist_x.array() == 0.0).all());
  }
}

// Text-level problems: no JSON, truncated, numbers beyond double, NaN literals (Python's json).
TEST(WeightsFile, FilesThatAreNotJsonAreRefusedWithPathAndCause) {
  const std::string good = sample_doc().dump();
  std::string overflow = good;
  overflow.replace(overflow.find("\"dist_x\":[") + 10, 0, "1e999,");
  std::string nan_literal = good;
  nan_literal.replace(nan_literal.find("\"mass\":[") + 8, 0, "NaN,");
  const struct {
    const char* name;
    std::string text;
    const char* message;
  } cases[] = {
      {"empty", "", "not a valid weights file: [json.exception.parse_error"},
      {"truncated", good.substr(0, good.size() / 2), "parse_error"},
      {"binary", std::string("\x89PNG\r\n", 6), "parse_error"},
      {"overflow", overflow, "number overflow"},
      {"nan_literal", nan_literal, "parse_error"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const auto path = test::temp_path(std::string(c.name) + ".json");
    {
      std::ofstream f(path, std::ios::binary);
      f << c.text;
    }
    EstimatorWeights out = sample_weights();
    std::string error;
    EXPECT_FALSE(read_weights_file(path.string(), out, error));
    std::filesystem::remove(path);
    EXPECT_EQ(error.rfind(path.string() + ": ", 0), 0u) << error;
    EXPECT_NE(error.find(c.message), std::string::npos) << error;
    expect_same(out, sample_weights());
  }
}

TEST(WeightsFile, MissingFileIsRefused) {
  EstimatorWeights out;
  std::string error;
  EXPECT_FALSE(read_weights_file("/nonexistent/dir/w.json", out, error));
  EXPECT_EQ(error, "/nonexistent/dir/w.json: cannot open: No such file or directory");
}

// A positive integer written without a decimal point is still a weight.
TEST(WeightsFile, IntegerValuesAreAccepted) {
  nlohmann::json doc = sample_doc();
  doc["networks"]["mass"][3] = 2;
  EstimatorWeights out;
  std::string error;
  ASSERT_TRUE(weights_from_json(doc, out, error)) << error;
  EXPECT_EQ(out.mass(3), 2.0);
}

}  // namespace
}  // namespace windhover::tools
