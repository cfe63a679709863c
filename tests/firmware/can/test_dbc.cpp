// docs/windhover.dbc must describe exactly the frames and signals of the codec's constexpr
// table (firmware/can/signal_table.hpp), so the two cannot drift apart.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/can/dronecan.hpp"
#include "firmware/can/signal_table.hpp"
#include "firmware/can/status_frame.hpp"
#include "firmware/safety/failsafe.hpp"

#ifndef WINDHOVER_SOURCE_DIR
#error "WINDHOVER_SOURCE_DIR must point at the repository root"
#endif

using namespace windhover::can;

namespace {

struct DbcSignal {
  std::string name;
  int start = -1;
  int length = -1;
  int byte_order = -1;  // 1 Intel, 0 Motorola
  bool is_signed = false;
  double factor = 0.0;
  double offset = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::string unit;
  std::string receivers;
};

struct DbcMessage {
  std::uint64_t id = 0;
  std::string name;
  int dlc = -1;
  std::string sender;
  std::vector<DbcSignal> signals;
};

struct Dbc {
  std::vector<std::string> nodes;
  std::vector<DbcMessage> messages;
  std::map<std::uint64_t, std::string> message_comments;
  std::vector<std::string> errors;
};

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string{} : s.substr(b, e - b + 1);
}

// Parses ` SG_ name : start|len@order sign (factor,offset) [min|max] "unit" receivers`.
bool parse_signal(const std::string& line, DbcSignal& s) {
  std::istringstream is(line);
  std::string tag, colon, layout, scale, range;
  if (!(is >> tag >> s.name >> colon) || tag != "SG_" || colon != ":") return false;
  if (!(is >> layout >> scale >> range)) return false;
  char bar = 0, at = 0, sign = 0;
  std::istringstream l(layout);
  if (!(l >> s.start >> bar >> s.length >> at >> s.byte_order >> sign) || bar != '|' || at != '@')
    return false;
  if (sign != '+' && sign != '-') return false;
  s.is_signed = sign == '-';
  char lp = 0, comma = 0, rp = 0;
  std::istringstream sc(scale);
  if (!(sc >> lp >> s.factor >> comma >> s.offset >> rp) || lp != '(' || comma != ',' || rp != ')')
    return false;
  char lb = 0, mid = 0, rb = 0;
  std::istringstream r(range);
  if (!(r >> lb >> s.min >> mid >> s.max >> rb) || lb != '[' || mid != '|' || rb != ']') return false;
  const auto q1 = line.find('"');
  const auto q2 = line.find('"', q1 + 1);
  if (q1 == std::string::npos || q2 == std::string::npos) return false;
  s.unit = line.substr(q1 + 1, q2 - q1 - 1);
  s.receivers = trim(line.substr(q2 + 1));
  return true;
}

Dbc load_dbc(const std::string& path) {
  Dbc dbc;
  std::ifstream in(path);
  if (!in) {
    dbc.errors.push_back("cannot open " + path);
    return dbc;
  }
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string t = trim(line);
    if (t.rfind("BU_:", 0) == 0) {
      std::istringstream is(t.substr(4));
      std::string node;
      while (is >> node) dbc.nodes.push_back(node);
    } else if (t.rfind("BO_ ", 0) == 0) {
      DbcMessage m;
      std::istringstream is(t.substr(4));
      std::string name;
      if (!(is >> m.id >> name >> m.dlc >> m.sender) || name.empty() || name.back() != ':') {
        dbc.errors.push_back("line " + std::to_string(n) + ": bad BO_");
        continue;
      }
      m.name = name.substr(0, name.size() - 1);
      dbc.messages.push_back(m);
    } else if (t.rfind("SG_ ", 0) == 0) {
      DbcSignal s;
      if (dbc.messages.empty() || !parse_signal(t, s)) {
        dbc.errors.push_back("line " + std::to_string(n) + ": bad SG_");
        continue;
      }
      dbc.messages.back().signals.push_back(s);
    } else if (t.rfind("CM_ BO_ ", 0) == 0) {
      std::istringstream is(t.substr(8));
      std::uint64_t id = 0;
      if (is >> id) dbc.message_comments[id] = t;
    }
  }
  return dbc;
}

const Dbc& project_dbc() {
  static const Dbc dbc = load_dbc(std::string(WINDHOVER_SOURCE_DIR) + "/docs/windhover.dbc");
  return dbc;
}

bool close(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::fmax(1.0, std::fabs(b)); }

}  // namespace

TEST(Dbc, ParsesWithoutErrors) {
  const Dbc& dbc = project_dbc();
  for (const auto& e : dbc.errors) ADD_FAILURE() << e;
  EXPECT_EQ(dbc.nodes, (std::vector<std::string>{"FC", "PLANT"}));
}

TEST(Dbc, FramesMatchTheCodecTable) {
  const Dbc& dbc = project_dbc();
  std::size_t next_signal = 0;
  std::size_t std_messages = 0;
  for (const DbcMessage& m : dbc.messages) {
    if (m.id & 0x80000000u) continue;  // extended: DroneCAN, checked below
    if (m.id == kIdFcStatus) continue;  // the flight controller's status frame, checked below
    ++std_messages;
    const std::size_t idx = frame_index(static_cast<std::uint32_t>(m.id));
    ASSERT_LT(idx, kFrameCount) << "DBC message " << m.id << " is not in the codec table";
    const FrameSpec& f = kFrameSpecs[idx];
    EXPECT_EQ(m.name, f.name);
    EXPECT_EQ(m.dlc, 8) << f.name;
    EXPECT_EQ(m.sender, "PLANT") << f.name;
    ASSERT_EQ(m.signals.size(), kSignalsPerFrame) << f.name;
    for (std::size_t k = 0; k < kSignalsPerFrame; ++k) {
      const DbcSignal& s = m.signals[k];
      const SignalSpec& spec = kSignals[idx * kSignalsPerFrame + k];
      ASSERT_EQ(spec.frame_id, f.id);
      SCOPED_TRACE(std::string(f.name) + "." + s.name);
      EXPECT_EQ(s.name, spec.name);
      EXPECT_EQ(s.start, spec.start_bit);
      EXPECT_EQ(s.length, spec.length);
      EXPECT_EQ(s.byte_order, 1) << "Intel";
      EXPECT_EQ(s.is_signed, spec.is_signed);
      EXPECT_EQ(s.factor, spec.scale) << "factor must parse to the same double";
      EXPECT_EQ(s.offset, 0.0);
      EXPECT_EQ(s.unit, spec.unit);
      EXPECT_EQ(s.receivers, "FC");
      // Range: the raw range times the factor (the counter never reaches 15).
      const double raw_min = spec.is_signed ? -std::ldexp(1.0, spec.length - 1) : 0.0;
      double raw_max = spec.is_signed ? std::ldexp(1.0, spec.length - 1) - 1.0
                                      : std::ldexp(1.0, spec.length) - 1.0;
      if (spec.name == "counter") raw_max = 14.0;
      EXPECT_TRUE(close(s.min, raw_min * spec.scale)) << s.min;
      EXPECT_TRUE(close(s.max, raw_max * spec.scale)) << s.max;
    }
    next_signal += kSignalsPerFrame;
  }
  EXPECT_EQ(std_messages, kFrameCount) << "every codec frame appears in the DBC exactly once";
  EXPECT_EQ(next_signal, kSignals.size());
  // Same order as the table: the snapshot order on the bus.
  std::size_t i = 0;
  for (const DbcMessage& m : dbc.messages) {
    if (m.id & 0x80000000u || m.id == kIdFcStatus) continue;
    ASSERT_LT(i, kFrameCount);
    EXPECT_EQ(m.id, kFrameSpecs[i++].id);
  }
}

TEST(Dbc, FailsafeStatusFrameMatchesItsCodec) {
  const Dbc& dbc = project_dbc();
  const DbcMessage* msg = nullptr;
  for (const DbcMessage& m : dbc.messages) {
    if (m.id == kIdFcStatus) msg = &m;
  }
  ASSERT_NE(msg, nullptr) << "0x120 missing from the DBC";
  EXPECT_EQ(msg->name, "FC_FAILSAFE_STATUS");
  EXPECT_EQ(msg->dlc, 8);
  EXPECT_EQ(msg->sender, "FC");
  ASSERT_EQ(msg->signals.size(), kFcStatusSignals.size());
  for (std::size_t k = 0; k < kFcStatusSignals.size(); ++k) {
    const DbcSignal& s = msg->signals[k];
    const StatusSignal& spec = kFcStatusSignals[k];
    SCOPED_TRACE(s.name);
    EXPECT_EQ(s.name, spec.name);
    EXPECT_EQ(s.start, spec.start_bit);
    EXPECT_EQ(s.length, spec.length);
    EXPECT_EQ(s.byte_order, 1);
    EXPECT_FALSE(s.is_signed);
    EXPECT_EQ(s.factor, 1.0);
    EXPECT_EQ(s.unit, spec.unit);
  }
  EXPECT_EQ(msg->signals[2].max, 3.0);  // motor_stop
  EXPECT_EQ(msg->signals[3].max, static_cast<double>(windhover::safety::kReasonCount - 1));
  EXPECT_TRUE(dbc.message_comments.count(kIdFcStatus));
  // The codec puts each field where the DBC says: a frame with only one field set.
  FcStatus st;
  st.transitions = 0xABCD;
  const auto f = encode_fc_status(st, AliveCounter(0));
  const auto at = static_cast<std::size_t>(msg->signals[4].start / 8);
  EXPECT_EQ(f.data[at], 0xCD);
  EXPECT_EQ(f.data[at + 1], 0xAB);
}

TEST(Dbc, DroneCanFramesAreListedWithAComment) {
  const Dbc& dbc = project_dbc();
  const std::uint64_t raw_id =
      0x80000000u | dronecan::message_id(8, dronecan::kRawCommandTypeId, 10);
  // Priorities as app::FlightConfig sends them (8 and 24); check_dbc_trace.py checks the DBC
  // against the frames of a real flight.
  const std::uint64_t ns_id =
      0x80000000u | dronecan::message_id(24, dronecan::kNodeStatusTypeId, 10);
  for (const std::uint64_t id : {raw_id, ns_id}) {
    bool found = false;
    for (const DbcMessage& m : dbc.messages) {
      if (m.id != id) continue;
      found = true;
      EXPECT_EQ(m.sender, "FC");
      EXPECT_EQ(m.dlc, 8);
      EXPECT_TRUE(m.signals.empty()) << "MSB-first DSDL fields are not DBC signals";
    }
    EXPECT_TRUE(found) << id;
    ASSERT_TRUE(dbc.message_comments.count(id)) << id;
  }
  EXPECT_NE(dbc.message_comments.at(raw_id).find("cannot be described as DBC signals"),
            std::string::npos);
}
