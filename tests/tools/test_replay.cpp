// windhover-replay's library: a recorded SITL flight replays without divergence for every
// estimator; a one-LSB change (to a recorded command, to a controller gain) is found at the
// tick where it acts; anomalies meet the live receivers; a cut trace replays its complete lines.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/can/dronecan.hpp"
#include "hal/mem/memory_bus.hpp"
#include "hal/mem/sim_clock.hpp"
#include "temp_path.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"
#include "tools/lib/io/trace_writer.hpp"
#include "tools/lib/replay/replay.hpp"
#include "tools/lib/io/trace_header.hpp"

namespace windhover::tools {
namespace {

namespace dc = can::dronecan;
using test::temp_path;

Scenario short_flight(estimation::Mode mode, double duration_s = 3.0) {
  Scenario sc;
  sc.estimator = mode;
  sc.duration_s = duration_s;
  return sc;
}

/// The trace of an in-process flight, as windhover-sim --trace writes it.
std::string record(const Scenario& sc) {
  const auto path = temp_path("replay_" + std::string(estimation::name(sc.estimator)) + ".log");
  {
    TraceWriter w(path.string(), "vcan0");
    EXPECT_TRUE(w.comment(trace_header(sc)));
    run_scenario(sc, nullptr, &w);
    EXPECT_TRUE(w.close());
  }
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::filesystem::remove(path);
  return ss.str();
}

TraceFile parse(const std::string& text) {
  std::istringstream is(text);
  return read_trace(is, "trace");
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream is(text);
  std::string l;
  while (std::getline(is, l)) v.push_back(l);
  return v;
}
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& l : v) s += l + "\n";
  return s;
}

ReplayReport replay_ok(const TraceFile& t, const app::FlightConfig& cfg, ReplayOptions opt = {}) {
  std::string error;
  const auto r = replay_trace(t, cfg, opt, error);
  EXPECT_TRUE(r.has_value()) << error;
  return r.value_or(ReplayReport{});
}

class ReplayEveryEstimator : public ::testing::TestWithParam<estimation::Mode> {};

TEST_P(ReplayEveryEstimator, RecordedFlightReplaysWithZeroDivergences) {
  const Scenario sc = short_flight(GetParam());
  const TraceFile t = parse(record(sc));
  ASSERT_EQ(t.error_count, 0u);
  ASSERT_FALSE(t.cut);
  // The header gives back the scenario the firmware flew.
  ScenarioFlags flags;
  bool found = false;
  std::string error;
  ASSERT_TRUE(read_trace_header(t.comments, flags, found, error)) << error;
  ASSERT_TRUE(found);
  EXPECT_EQ(flags.estimator, estimation::name(sc.estimator));
  const ReplayReport r = replay_ok(t, flight_config(to_scenario(flags)));
  EXPECT_TRUE(r.match());
  EXPECT_EQ(r.ticks, 300u);
  EXPECT_EQ(r.compared, 300u);
  EXPECT_EQ(r.equal, 300u);
  EXPECT_EQ(r.divergent, 0u);
  EXPECT_FALSE(r.first_divergence);
  EXPECT_EQ(r.replayed_commands, 300u);
  EXPECT_EQ(r.frames, 301u * 10u - 10u) << "every sensor and truth frame of the stepped ticks";
  EXPECT_EQ(r.after_last_tick, 10u) << "the final snapshot, which no step answers";
  EXPECT_EQ(r.refused_total, 0u);
  EXPECT_EQ(r.fc.missed_snapshots, 0u);
  if (sc.estimator == estimation::Mode::kNeuro) {
    EXPECT_GT(r.fc.snapshots, 200u) << "the networks trained at 2 s and learned online after";
  }
}

INSTANTIATE_TEST_SUITE_P(, ReplayEveryEstimator,
                         ::testing::Values(estimation::Mode::kNominal, estimation::Mode::kNeuro,
                                           estimation::Mode::kOracle, estimation::Mode::kDob,
                                           estimation::Mode::kRls),
                         [](const auto& p) { return std::string(estimation::name(p.param)); });

// Index of the line holding the recorded RawCommand of tick k.
std::size_t command_line(const std::vector<std::string>& lines, std::uint64_t k) {
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find(" 0804060A#") != std::string::npos && seen++ == k) return i;
  }
  return lines.size();
}

TEST(Replay, OneLsbChangeToOneRecordedCommandIsReportedAtItsTick) {
  const Scenario sc = short_flight(estimation::Mode::kNominal);
  auto lines = lines_of(record(sc));
  const std::uint64_t k = 123;
  const std::size_t i = command_line(lines, k);
  ASSERT_LT(i, lines.size());
  CandumpRecord rec;
  ASSERT_TRUE(parse_candump_line(lines[i], rec).ok());
  dc::RawCommand cmd;
  dc::TransferInfo info;
  ASSERT_EQ(dc::decode_raw_command(rec.frame, cmd, info), dc::Status::kOk);
  ++cmd.cmd[2];  // one LSB of the third rotor's command
  ASSERT_EQ(dc::encode_raw_command(std::span(cmd.cmd.data(), cmd.count), info.priority, info.source_node,
                                   info.transfer_id, rec.frame),
            dc::Status::kOk);
  lines[i] = *format_candump_line(rec);
  const ReplayReport r = replay_ok(parse(join(lines)), flight_config(sc));
  EXPECT_FALSE(r.match());
  EXPECT_EQ(r.divergent, 1u) << "open loop: the commands after it still match";
  EXPECT_EQ(r.equal, 299u);
  ASSERT_TRUE(r.first_divergence);
  const Divergence& d = *r.first_divergence;
  EXPECT_EQ(d.tick, k);
  EXPECT_DOUBLE_EQ(d.t_s, 1.23);
  EXPECT_EQ(d.line, i + 1);
  EXPECT_EQ(d.field, "cmd[2]");
  EXPECT_EQ(d.recorded_lsb - d.replayed_lsb, 1);
  EXPECT_EQ(d.unit, "rad/s");
  EXPECT_NEAR(d.recorded_value - d.replayed_value, flight_config(sc).vehicle.omega_max_radps / 8191.0, 1e-9);
  EXPECT_NE(describe(d).find("tick 123"), std::string::npos) << describe(d);

  // Within a tolerance of one LSB in rad/s it is a match; within half an LSB it is not.
  ReplayOptions loose;
  loose.tolerance_radps = flight_config(sc).vehicle.omega_max_radps / 8191.0 * 1.01;
  EXPECT_TRUE(replay_ok(parse(join(lines)), flight_config(sc), loose).match());
  loose.tolerance_radps /= 2.0;
  EXPECT_FALSE(replay_ok(parse(join(lines)), flight_config(sc), loose).match());
  // A window that ends before it does not see it.
  ReplayOptions early;
  early.to_s = 1.22;
  const ReplayReport e = replay_ok(parse(join(lines)), flight_config(sc), early);
  EXPECT_TRUE(e.match());
  EXPECT_EQ(e.compared, 123u);
}

// The first tick at which two flight tasks, one with cfg_a and one with cfg_b, fed the same
// recorded input frames, command different values: computed here without the replay code.
struct FirstDifference {
  std::uint64_t tick = 0;
  std::size_t rotor = 0;
  bool found = false;
  std::uint64_t ticks_differing = 0;
};
FirstDifference first_difference(const TraceFile& t, const app::FlightConfig& cfg_a,
                                 const app::FlightConfig& cfg_b) {
  hal::SimClock clock;
  hal::MemoryBus bus(clock);
  hal::MemoryBus::Port* src = bus.attach();
  hal::MemoryBus::Port* pa = bus.attach();
  hal::MemoryBus::Port* pb = bus.attach();
  const auto a = std::make_unique<app::FlightTask>(cfg_a, *pa);
  const auto b = std::make_unique<app::FlightTask>(cfg_b, *pb);
  FirstDifference out;
  std::size_t i = 0;
  for (std::uint64_t k = 0; k < 300; ++k) {
    for (; i < t.records.size() && t.records[i].rec.timestamp_us <= k * 10000u; ++i) {
      const hal::CanFrame& f = t.records[i].rec.frame;
      if (!f.extended) src->send(f);  // the plant's frames; the recorded commands are not input
    }
    a->step();
    b->step();
    hal::ReceivedFrame rf;
    while (src->receive(rf)) {
    }
    for (std::size_t r = 0; r < 4; ++r) {
      if (a->telemetry().esc_cmd[r] != b->telemetry().esc_cmd[r]) {
        if (!out.found) out = {k, r, true, 0};
        ++out.ticks_differing;
        break;
      }
    }
  }
  return out;
}

TEST(Replay, OneLsbChangeToAControllerGainIsFoundWhereItFirstActs) {
  const Scenario sc = short_flight(estimation::Mode::kNominal);
  const TraceFile t = parse(record(sc));
  const app::FlightConfig cfg = flight_config(sc);
  // One LSB of kp_z held with 10 fractional bits (a 16-bit Q6.10 gain, 2^-10 = 0.05 % of 2.0).
  // The rotor commands are int14 (one LSB = 0.012 % of full scale), so a gain change much
  // smaller than that cannot show in them: see below and docs/replay.md.
  app::FlightConfig changed = cfg;
  changed.gains.z.kp = cfg.gains.z.kp + std::ldexp(1.0, -10);
  const FirstDifference expected = first_difference(t, cfg, changed);
  ASSERT_TRUE(expected.found) << "a 2^-10 change of kp_z must reach some int14 command in 3 s";
  const ReplayReport r = replay_ok(t, changed);
  EXPECT_FALSE(r.match());
  ASSERT_TRUE(r.first_divergence);
  EXPECT_EQ(r.first_divergence->tick, expected.tick);
  EXPECT_EQ(r.first_divergence->field, "cmd[" + std::to_string(expected.rotor) + "]");
  EXPECT_EQ(std::abs(r.first_divergence->recorded_lsb - r.first_divergence->replayed_lsb), 1);
  EXPECT_EQ(r.divergent, expected.ticks_differing);
  EXPECT_EQ(r.equal, 300u - expected.ticks_differing);

  // Smaller changes (2^-16, one unit in the last place of the double) change no int14 command
  // within the 3 s; the independent pair of tasks says so too, and the replay does not invent
  // a divergence.
  for (const double kp : {cfg.gains.z.kp + std::ldexp(1.0, -16), std::nextafter(cfg.gains.z.kp, 10.0)}) {
    changed.gains.z.kp = kp;
    EXPECT_FALSE(first_difference(t, cfg, changed).found);
    EXPECT_TRUE(replay_ok(t, changed).match());
  }
}

TEST(Replay, AnomaliesMeetTheLiveReceiversAndAreListed) {
  const Scenario sc = short_flight(estimation::Mode::kNominal);
  auto lines = lines_of(record(sc));
  // Tick 50: its 0x103 is corrupted (one bit of the payload flipped, CRC no longer matches).
  // Tick 80: its 0x105 is repeated. Tick 100: its 0x100 is dropped. Tick 150: 0x101 and 0x102
  // are swapped (both still carry the tick's counter: the set completes).
  const auto find = [&](std::uint64_t k, const char* id) {
    char ts[64];  // room for any 64-bit tick: g++ -O1 warns (format-truncation) at 32
    std::snprintf(ts, sizeof ts, "(%010llu.%06llu) vcan0 %s#", static_cast<unsigned long long>(k / 100),
                  static_cast<unsigned long long>((k % 100) * 10000), id);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (lines[i].rfind(ts, 0) == 0) return i;
    }
    ADD_FAILURE() << "no " << ts;
    return std::size_t{0};
  };
  std::size_t i = find(50, "103");
  char& c = lines[i].back();
  c = c == '0' ? '1' : '0';
  const std::size_t corrupted_line = i + 1;
  i = find(150, "101");
  std::swap(lines[i], lines[i + 1]);
  i = find(100, "100");
  lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
  i = find(80, "105");
  lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
  const ReplayReport r = replay_ok(parse(join(lines)), flight_config(sc));
  EXPECT_EQ(r.refused_total, 2u);
  EXPECT_EQ(r.refused_by_reason.at("bad_crc"), 1u);
  EXPECT_EQ(r.refused_by_reason.at("repeated"), 1u);
  ASSERT_EQ(r.refused.size(), 2u);
  EXPECT_EQ(r.refused[0].line, corrupted_line);
  EXPECT_EQ(r.refused[0].tick, 50u);
  EXPECT_EQ(r.refused[0].id, 0x103u);
  EXPECT_EQ(r.refused[1].tick, 80u);
  EXPECT_EQ(r.refused[1].reason, "repeated");
  // The corrupt frame and the missing one each leave their set incomplete, but cost only their
  // own signals: the flight task's receiver holds them one period (docs/can-protocol.md,
  // "Frames lost from a snapshot"), so no tick goes without a snapshot; the held values differ
  // from the lost ones, so the replayed command differs from the recorded one there.
  EXPECT_EQ(r.incomplete_snapshots, 2u);
  EXPECT_EQ(r.fc.missed_snapshots, 0u);
  ASSERT_TRUE(r.first_divergence);
  EXPECT_EQ(r.first_divergence->tick, 50u);
  EXPECT_EQ(r.first_divergence->field, "cmd[0]");
  EXPECT_TRUE(r.first_divergence->recorded_present);
  EXPECT_TRUE(r.first_divergence->replayed_present);
  // A frame stamped before the one before it (tick 200's 0x1F1 moved after tick 201's 0x100)
  // is counted and delivered where it stands: the truth pair still completes, and the nominal
  // estimator does not use it, so the commands match.
  lines = lines_of(record(sc));
  const std::size_t from = find(200, "1F1");
  const std::size_t to = find(201, "100");
  lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(to) + 1, lines[from]);
  lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(from));
  const ReplayReport rb = replay_ok(parse(join(lines)), flight_config(sc));
  EXPECT_EQ(rb.timestamps_backwards, 1u);
  EXPECT_EQ(rb.refused_total, 0u);
  EXPECT_TRUE(rb.match());
}

TEST(Replay, CutTraceReplaysItsCompleteLinesAndSaysItWasCut) {
  const Scenario sc = short_flight(estimation::Mode::kNominal);
  std::string text = record(sc);
  // Cut in the middle of the RawCommand of tick 250, as a killed writer leaves a file.
  const auto lines = lines_of(text);
  const std::size_t i = command_line(lines, 250);
  std::string cut;
  for (std::size_t j = 0; j < i; ++j) cut += lines[j] + "\n";
  cut += lines[i].substr(0, lines[i].size() - 5);
  const TraceFile t = parse(cut);
  EXPECT_EQ(t.error_count, 0u);
  ASSERT_TRUE(t.cut);
  EXPECT_EQ(t.cut->line, i + 1);
  const ReplayReport r = replay_ok(t, flight_config(sc));
  EXPECT_TRUE(r.match());
  EXPECT_EQ(r.compared, 250u) << "ticks 0..249, whose commands are complete";
  EXPECT_EQ(r.last_tick, 249u);
}

// A lockstep flight recorded on vcan carries kernel timestamps, not the 10 ms grid: stamped
// here with arbitrary increasing times, the trace replays by snapshot, not by time.
TEST(Replay, TracesOffTheTimeGridReplayBySnapshot) {
  const Scenario sc = short_flight(estimation::Mode::kNeuro);
  auto lines = lines_of(record(sc));
  std::uint64_t t_us = 1797352092000000u;
  std::uint64_t state = 7;
  for (std::string& l : lines) {
    if (l.empty() || l[0] != '(') continue;
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    t_us += 50 + (state >> 40) % 3000;  // 50 us .. 3 ms apart: about 16 ms a tick, irregular
    CandumpRecord rec;
    ASSERT_TRUE(parse_candump_line(l, rec).ok());
    rec.timestamp_us = t_us;
    l = *format_candump_line(rec);
  }
  const TraceFile t = parse(join(lines));
  ReplayOptions by_snapshot;
  by_snapshot.ticks = TickSource::kSnapshot;
  const ReplayReport r = replay_ok(t, flight_config(sc), by_snapshot);
  EXPECT_TRUE(r.match());
  EXPECT_EQ(r.compared, 300u);
  EXPECT_EQ(r.equal, 300u);
  EXPECT_FALSE(replay_ok(t, flight_config(sc)).match()) << "by time the ticks are wrong";
}

TEST(Replay, NothingToCompareIsAnError) {
  std::string error;
  const TraceFile plant_only = parse("(0.000000) vcan0 100#00\n");
  EXPECT_FALSE(replay_trace(plant_only, app::FlightConfig{}, {}, error));
  EXPECT_NE(error.find("nothing to compare"), std::string::npos) << error;
  const TraceFile empty = parse("# nothing\n");
  EXPECT_FALSE(replay_trace(empty, app::FlightConfig{}, {}, error));
}

TEST(TraceHeader, RoundTripsAndRefusesBadValues) {
  Scenario sc;
  sc.trajectory = trajectory::Kind::kCircular;
  sc.estimator = estimation::Mode::kOracle;
  sc.seed = 42;
  sc.duration_s = 2.5;
  sc.vehicle.reversible_rotors = false;
  ScenarioFlags f;
  bool found = false;
  std::string error;
  ASSERT_TRUE(read_trace_header({"other comment", trace_header(sc)}, f, found, error)) << error;
  ASSERT_TRUE(found);
  const Scenario back = to_scenario(f);
  EXPECT_EQ(back.trajectory, sc.trajectory);
  EXPECT_EQ(back.estimator, sc.estimator);
  EXPECT_EQ(back.seed, 42u);
  EXPECT_EQ(back.duration_s, 2.5);
  EXPECT_FALSE(back.vehicle.reversible_rotors);
  EXPECT_EQ(back.estimator_settings.schedule, estimation::Schedule::kPeriod);
  EXPECT_TRUE(back.estimator_settings.mass_handover);  // the defaults since issue 23
  EXPECT_EQ(back.estimator_settings.bootstrap, estimation::Bootstrap::kRls);
  EXPECT_LT(trace_header(sc).size(), 390u) << "canplayer's comment buffer";
  // The schedule, the hand-over and the bootstrap travel; v1 and v2 headers mean what they
  // were recorded under.
  sc.estimator_settings.schedule = estimation::Schedule::kCoarse;
  sc.estimator_settings.mass_handover = false;
  sc.estimator_settings.bootstrap = estimation::Bootstrap::kDob;
  ScenarioFlags c;
  ASSERT_TRUE(read_trace_header({trace_header(sc)}, c, found, error)) << error;
  EXPECT_EQ(to_scenario(c).estimator_settings.schedule, estimation::Schedule::kCoarse);
  EXPECT_FALSE(to_scenario(c).estimator_settings.mass_handover);
  EXPECT_EQ(to_scenario(c).estimator_settings.bootstrap, estimation::Bootstrap::kDob);
  ScenarioFlags v1;
  ASSERT_TRUE(read_trace_header({"windhover-trace v1 estimator=neuro seed=3"}, v1, found, error)) << error;
  EXPECT_EQ(to_scenario(v1).estimator_settings.schedule, estimation::Schedule::kCoarse);
  EXPECT_FALSE(to_scenario(v1).estimator_settings.mass_handover);
  EXPECT_EQ(to_scenario(v1).estimator_settings.bootstrap, estimation::Bootstrap::kNone);
  ScenarioFlags v2;
  ASSERT_TRUE(read_trace_header({"windhover-trace v2 estimator=neuro seed=3 mass-handover=on schedule=period"}, v2,
                                found, error))
      << error;
  EXPECT_TRUE(to_scenario(v2).estimator_settings.mass_handover);
  EXPECT_EQ(to_scenario(v2).estimator_settings.bootstrap, estimation::Bootstrap::kNone);
  for (const char* bad : {"windhover-trace v4 seed=1", "windhover-trace v2 seed=x", "windhover-trace v2 colour=red",
                          "windhover-trace v2 estimator=magic", "windhover-trace v2 seed",
                          "windhover-trace v2 schedule=fast", "windhover-trace v2 mass-handover=yes",
                          "windhover-trace v1 schedule=period", "windhover-trace v2 bootstrap=rls",
                          "windhover-trace v3 bootstrap=magic", "windhover-trace v3 bootstrap="}) {
    ScenarioFlags g;
    EXPECT_FALSE(read_trace_header({bad}, g, found, error)) << bad;
    EXPECT_FALSE(error.empty());
  }
  ScenarioFlags none;
  EXPECT_TRUE(read_trace_header({"just a note"}, none, found, error));
  EXPECT_FALSE(found);
}

}  // namespace
}  // namespace windhover::tools
