// Issue 2, "Must show": the same scenario run twice gives byte-identical traces; the trace
// carries what the flight task commanded.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "firmware/can/dronecan.hpp"
#include "tools/lib/io/candump_log.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"
#include "tools/lib/io/trace_writer.hpp"

namespace windhover {
namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("windhover_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" + name);
}

std::string trace_of(const tools::Scenario& sc, const std::string& name) {
  const auto path = temp_path(name);
  {
    tools::TraceWriter w(path.string(), "vcan0");
    EXPECT_TRUE(w.ok());
    tools::run_scenario(sc, nullptr, &w);
    EXPECT_TRUE(w.close());
  }
  std::string s = slurp(path);
  std::filesystem::remove(path);
  return s;
}

TEST(Determinism, SameScenarioTwiceGivesByteIdenticalTraces) {
  tools::Scenario sc;  // default: helical lemniscate, payload step
  const std::string a = trace_of(sc, "a.log");
  const std::string b = trace_of(sc, "b.log");
  ASSERT_GT(a.size(), 100000u);
  EXPECT_EQ(a, b);
  // The comparison can fail: another scenario gives another trace.
  tools::Scenario other = sc;
  other.trajectory = trajectory::Kind::kHelical;
  EXPECT_NE(trace_of(other, "c.log"), a);
}

// Every RawCommand in the trace decodes to the command the flight task logged for that tick.
class CommandRecorder final : public tools::RunObserver {
 public:
  std::vector<std::array<std::int16_t, 4>> commands;
  void on_tick(const tools::TickRecord& r) override {
    if (r.fc != nullptr && r.fc->commanded) commands.push_back(r.fc->esc_cmd);
  }
};

TEST(Determinism, TraceCarriesTheCommandsTheFlightTaskSent) {
  tools::Scenario sc;
  sc.duration_s = 2.0;
  const auto path = temp_path("cmd.log");
  CommandRecorder rec;
  {
    tools::TraceWriter w(path.string(), "vcan0");
    tools::run_scenario(sc, &rec, &w);
    ASSERT_TRUE(w.close());
  }
  std::ifstream in(path);
  tools::CandumpReader reader(in);
  tools::CandumpRecord r;
  tools::CandumpError err;
  std::size_t n = 0;
  for (;;) {
    const auto res = reader.next(r, err);
    if (res == tools::CandumpReader::Result::kEof) break;
    ASSERT_EQ(res, tools::CandumpReader::Result::kRecord) << err.to_string();
    can::dronecan::RawCommand cmd;
    can::dronecan::TransferInfo info;
    if (can::dronecan::decode_raw_command(r.frame, cmd, info) != can::dronecan::Status::kOk) continue;
    ASSERT_LT(n, rec.commands.size());
    ASSERT_EQ(cmd.count, 4u);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(cmd.cmd[i], rec.commands[n][i]) << "command " << n;
    EXPECT_EQ(info.transfer_id, n % 32);
    EXPECT_EQ(r.timestamp_us, n * 10000u);
    ++n;
  }
  EXPECT_EQ(n, 200u);
  EXPECT_EQ(n, rec.commands.size());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace windhover
