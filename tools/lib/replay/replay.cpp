#include "tools/lib/replay/replay.hpp"
#include "tools/lib/io/input_file.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <memory>

#include "firmware/can/dronecan.hpp"
#include "firmware/can/esc_scaling.hpp"
#include "firmware/can/sensor_frames.hpp"
#include "firmware/control/vehicle.hpp"

namespace windhover::tools {

namespace dc = can::dronecan;

std::string TraceFile::locate(const CandumpError& e) const {
  std::string s = name + ":" + std::to_string(e.line);
  if (e.column != 0) s += ":" + std::to_string(e.column);
  s += ": ";
  s += to_string(e.status);
  if (!e.reason.empty()) s += ": " + e.reason;
  return s;
}

TraceFile read_trace(std::istream& is, std::string name) {
  TraceFile t;
  t.name = std::move(name);
  CandumpReader reader(is);
  CandumpRecord rec;
  CandumpError err;
  for (;;) {
    const CandumpReader::Result r = reader.next(rec, err);
    if (r == CandumpReader::Result::kEof) break;
    if (r == CandumpReader::Result::kError) {
      if (t.errors.size() < TraceFile::kMaxErrors) t.errors.push_back(err);
      ++t.error_count;
      continue;
    }
    t.records.push_back({rec, reader.line_number()});
  }
  t.comments = reader.comments();
  if (reader.truncated()) t.cut = reader.truncation();
  t.lines = reader.line_number();
  return t;
}

bool read_trace_file(const std::string& path, TraceFile& out, std::string& error) {
  if (!check_input_file(path, InputKind::kTrace, error)) return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot open " + path + ": " + std::strerror(errno);
    return false;
  }
  // libstdc++'s filebuf throws when read(2) fails (EIO, EISDIR on a special file).
  try {
    out = read_trace(in, path);
  } catch (const std::ios_base::failure& e) {
    error = "cannot read " + path + ": " + e.what();
    return false;
  }
  return true;
}

namespace {

void count(KindCounts& c, const CandumpRecord& r) {
  if (r.fd) {
    ++c.fd;
  } else if (r.frame.error) {
    ++c.error;
  } else if (r.frame.remote) {
    ++c.remote;
  } else if (r.frame.extended) {
    ++c.extended;
  } else {
    ++c.standard;
  }
}

const char* reason_name(can::RxStatus s) {
  switch (s) {
    case can::RxStatus::kRepeated: return "repeated";
    case can::RxStatus::kWrongSequence: return "wrong_sequence";
    case can::RxStatus::kBadCrc: return "bad_crc";
    case can::RxStatus::kBadDlc: return "bad_dlc";
    case can::RxStatus::kMalformed: return "malformed";
    default: return "accepted";
  }
}

// The flight task's view of the trace: a port that delivers what the replay pushes and keeps
// what the task sends.
class ReplayPort final : public hal::CanPort {
 public:
  hal::SendStatus send(const hal::CanFrame& frame) noexcept override {
    sent.push_back(frame);
    return hal::SendStatus::kOk;
  }
  bool receive(hal::ReceivedFrame& out) noexcept override {
    if (queue.empty()) return false;
    out = queue.front();
    queue.pop_front();
    return true;
  }
  std::deque<hal::ReceivedFrame> queue;
  std::vector<hal::CanFrame> sent;
};

/// The node's own output: a RawCommand or NodeStatus from node_id.
enum class Output : std::uint8_t { kNone, kRawCommand, kNodeStatus };
Output output_of(const hal::CanFrame& f, std::uint8_t node_id) {
  if (!f.extended || f.remote || f.error) return Output::kNone;
  dc::RawCommand cmd;
  dc::TransferInfo info;
  if (dc::decode_raw_command(f, cmd, info) == dc::Status::kOk) {
    return info.source_node == node_id ? Output::kRawCommand : Output::kNone;
  }
  dc::NodeStatus ns;
  if (dc::decode_node_status(f, ns, info) == dc::Status::kOk && info.source_node == node_id) {
    return Output::kNodeStatus;
  }
  return Output::kNone;
}

struct Decoded {
  bool ok = false;
  dc::RawCommand cmd;
  dc::TransferInfo info;
};
Decoded decode(const hal::CanFrame& f) {
  Decoded d;
  d.ok = dc::decode_raw_command(f, d.cmd, d.info) == dc::Status::kOk;
  return d;
}

/// Compares two RawCommand frames field by field: count, priority, transfer ID, then each
/// command value (bit-exact, or within tol [rad/s]). true when equal; else d gets the first
/// differing field. max_lsb grows to the largest command-value difference seen.
bool same_command(const hal::CanFrame& fa, const hal::CanFrame& fb, double omega_max, double tol,
                  Divergence& d, std::int64_t& max_lsb) {
  const Decoded a = decode(fa);
  const Decoded b = decode(fb);
  bool same = true;
  const auto field = [&](const std::string& name, std::int64_t ra, std::int64_t rb, double pa, double pb,
                         const char* unit, double t) {
    if (!same) return;
    const bool eq = t > 0.0 ? std::fabs(pa - pb) <= t : ra == rb;
    if (eq) return;
    same = false;
    d.field = name;
    d.recorded_lsb = ra;
    d.replayed_lsb = rb;
    d.recorded_value = pa;
    d.replayed_value = pb;
    d.unit = unit;
  };
  field("count", a.cmd.count, b.cmd.count, a.cmd.count, b.cmd.count, "", 0.0);
  field("priority", a.info.priority, b.info.priority, a.info.priority, b.info.priority, "", 0.0);
  field("transfer_id", a.info.transfer_id, b.info.transfer_id, a.info.transfer_id, b.info.transfer_id, "",
        0.0);
  for (std::size_t j = 0; j < a.cmd.count && j < b.cmd.count; ++j) {
    const std::int64_t ra = a.cmd.cmd[j];
    const std::int64_t rb = b.cmd.cmd[j];
    max_lsb = std::max(max_lsb, ra > rb ? ra - rb : rb - ra);
    field("cmd[" + std::to_string(j) + "]", ra, rb, can::cmd_to_rotor_speed(a.cmd.cmd[j], omega_max),
          can::cmd_to_rotor_speed(b.cmd.cmd[j], omega_max), "rad/s", tol);
  }
  return same;
}

// The host's flight task behind a port that delivers what the replay pushes and keeps what
// the task sends.
class HostTarget final : public ReplayTarget {
 public:
  HostTarget(const app::FlightConfig& config, TaskSetup setup, void* context)
      : config_(config), setup_(setup), context_(context) {}
  bool start(std::string& error) override {
    // On the heap: the flight task carries the estimators' training workspace.
    task_ = std::make_unique<app::FlightTask>(config_, port_);
    return setup_ == nullptr || setup_(*task_, context_, error);
  }
  bool step(const std::vector<hal::ReceivedFrame>& in, std::vector<hal::CanFrame>& sent,
            std::string& /*error*/) override {
    port_.queue.insert(port_.queue.end(), in.begin(), in.end());
    port_.sent.clear();
    task_->step();
    sent.swap(port_.sent);
    return true;
  }
  bool finish(app::FlightCounters& counters, std::string& /*error*/) override {
    counters = task_->counters();
    return true;
  }

 private:
  app::FlightConfig config_;
  TaskSetup setup_;
  void* context_;
  ReplayPort port_;
  std::unique_ptr<app::FlightTask> task_;
};

}  // namespace

std::string hex32(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08X", v);
  return b;
}

bool is_node_output(const CandumpRecord& record, std::uint8_t node_id) {
  return !record.fd && output_of(record.frame, node_id) != Output::kNone;
}

TraceCounts count_frames(const TraceFile& trace) {
  TraceCounts c;
  for (const TraceRecord& r : trace.records) {
    count(c.all, r.rec);
    count(c.by_iface[r.rec.iface], r.rec);
  }
  return c;
}

std::optional<ReplayReport> replay_trace(const TraceFile& trace, const app::FlightConfig& config,
                                         const ReplayOptions& opt, std::string& error,
                                         TaskSetup setup, void* setup_context) {
  HostTarget host(config, setup, setup_context);
  return replay_trace(trace, config, opt, host, error);
}

std::optional<ReplayReport> replay_trace(const TraceFile& trace, const app::FlightConfig& config,
                                         const ReplayOptions& opt, ReplayTarget& target,
                                         std::string& error) {
  ReplayReport rep;
  // The interface: given, or the one the first sensor frame came on.
  rep.iface = opt.iface;
  if (rep.iface.empty()) {
    for (const TraceRecord& r : trace.records) {
      const hal::CanFrame& f = r.rec.frame;
      if (!r.rec.fd && !f.extended && !f.remote && !f.error && f.id >= can::kIdSensPosXy &&
          f.id <= can::kIdSensRateRTick) {
        rep.iface = r.rec.iface;
        break;
      }
    }
    if (rep.iface.empty() && !trace.records.empty()) rep.iface = trace.records.front().rec.iface;
  }
  // The records replayed, with their ticks.
  struct Item {
    const TraceRecord* r;
    std::uint64_t tick;
    Output out;
  };
  std::vector<Item> items;
  items.reserve(trace.records.size());
  const auto period_us = static_cast<std::uint64_t>(std::llround(control::kTs_s * 1e6));
  std::optional<std::uint64_t> t0;
  std::uint64_t prev_t = 0;
  std::uint64_t cur_tick = 0;
  bool seen_snapshot = false;
  std::optional<std::uint64_t> last_output_tick;
  for (const TraceRecord& r : trace.records) {
    if (r.rec.iface != rep.iface) {
      ++rep.skipped_other_iface;
      continue;
    }
    if (r.rec.fd) {
      ++rep.skipped_fd;
      continue;
    }
    const std::uint64_t t = r.rec.timestamp_us;
    if (!t0) t0 = t;
    if (t < prev_t) ++rep.timestamps_backwards;
    prev_t = t;
    if (opt.ticks == TickSource::kSnapshot) {
      // Each snapshot's first frame (0x100) opens the next tick; the first one opens tick 0.
      const hal::CanFrame& f = r.rec.frame;
      if (!f.extended && !f.remote && !f.error && f.id == can::kIdSensPosXy) {
        if (seen_snapshot) ++cur_tick;
        seen_snapshot = true;
      }
    } else {
      // A frame stamped before its predecessor is delivered where it stands in the file.
      const std::uint64_t tick = t >= *t0 ? (t - *t0 + period_us / 2) / period_us : 0;
      cur_tick = std::max(cur_tick, tick);
    }
    const Output out = output_of(r.rec.frame, config.node_id);
    items.push_back({&r, cur_tick, out});
    if (out != Output::kNone) last_output_tick = cur_tick;
  }
  if (items.empty()) {
    error = "no classic CAN frame on interface '" + rep.iface + "'";
    return std::nullopt;
  }
  if (!last_output_tick) {
    error = "no RawCommand or NodeStatus of node " + std::to_string(config.node_id) + " on '" +
            rep.iface + "': nothing to compare";
    return std::nullopt;
  }
  rep.first_tick = 0;
  rep.last_tick = *last_output_tick;
  // By snapshot, a recorded command may stand in the file after frames of later snapshots (a
  // live fc that fell behind its sender): the commands are compared in their order instead,
  // the i-th sent with the i-th recorded, over every snapshot while recorded commands remain.
  const bool in_order = opt.ticks == TickSource::kSnapshot;
  std::vector<const Item*> all_recorded;
  if (in_order) {
    for (const Item& it : items) {
      if (it.out == Output::kRawCommand) all_recorded.push_back(&it);
    }
    rep.last_tick = cur_tick;
  }
  std::size_t next_recorded = 0;

  if (!target.start(error)) return std::nullopt;
  // The receivers' verdict on each frame: a second pair fed the same frames in the same order
  // reaches the same states as the task's own (they are deterministic state machines).
  can::SensorReceiver sensors;
  can::TruthReceiver truth;
  const double omega_max = config.vehicle.omega_max_radps;

  const auto note = [&](const Divergence& d) {
    ++rep.divergent;
    if (!rep.first_divergence) rep.first_divergence = d;
  };
  const auto compare = [&](std::uint64_t k, const std::vector<const Item*>& recorded,
                           const std::vector<hal::CanFrame>& replayed) {
    const double t_s = static_cast<double>(k) * control::kTs_s;
    const bool in_window = t_s >= opt.from_s - 1e-9 && t_s <= opt.to_s + 1e-9;
    const std::size_t n = std::max(recorded.size(), replayed.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!in_window) continue;
      Divergence d;
      d.tick = k;
      d.t_s = t_s;
      if (i < recorded.size()) {
        d.line = recorded[i]->r->line;
        d.frame_id = recorded[i]->r->rec.frame.id;
        ++rep.compared;
      } else {
        d.frame_id = replayed[i].id;
      }
      if (i >= replayed.size() || i >= recorded.size()) {
        d.field = "frame";
        d.recorded_present = i < recorded.size();
        d.replayed_present = i < replayed.size();
        note(d);
        continue;
      }
      const bool same = same_command(recorded[i]->r->rec.frame, replayed[i], omega_max, opt.tolerance_radps,
                                     d, rep.max_difference_lsb);
      if (same) {
        ++rep.equal;
      } else {
        note(d);
      }
    }
  };

  const auto start = std::chrono::steady_clock::now();
  std::size_t idx = 0;
  std::vector<const Item*> recorded;
  std::vector<hal::ReceivedFrame> in;
  std::vector<hal::CanFrame> sent;
  for (std::uint64_t k = 0; k <= rep.last_tick; ++k) {
    if (in_order && next_recorded == all_recorded.size()) {
      rep.last_tick = k == 0 ? 0 : k - 1;
      break;
    }
    if (static_cast<double>(k) * control::kTs_s > opt.to_s + 1e-9) break;
    recorded.clear();
    in.clear();
    for (; idx < items.size() && items[idx].tick <= k; ++idx) {
      const Item& it = items[idx];
      if (it.out != Output::kNone) {
        ++rep.recorded_outputs;
        if (it.out == Output::kRawCommand) {
          ++rep.recorded_commands;
          if (!in_order) recorded.push_back(&it);
        }
        continue;
      }
      const hal::CanFrame& f = it.r->rec.frame;
      const hal::ReceivedFrame timed{f, it.r->rec.timestamp_us};  // as the flight task sees it
      can::RxStatus st = sensors.on_frame(timed);
      if (st == can::RxStatus::kUnknownId) st = truth.on_frame(timed);
      if (st == can::RxStatus::kUnknownId) {
        ++rep.foreign_frames;
      } else if (!can::accepted(st)) {
        ++rep.refused_total;
        ++rep.refused_by_reason[reason_name(st)];
        if (rep.refused.size() < opt.max_listed) rep.refused.push_back({it.r->line, it.tick, f.id, reason_name(st)});
      }
      in.push_back({f, it.r->rec.timestamp_us});
      ++rep.frames;
    }
    {
      can::SensorSample s{};
      can::TruthSample t{};
      (void)sensors.take(s);
      (void)truth.take(t);
    }
    if (!target.step(in, sent, error)) {
      error = "tick " + std::to_string(k) + ": " + error;
      return std::nullopt;
    }
    ++rep.ticks;
    std::vector<hal::CanFrame> replayed;
    for (const hal::CanFrame& f : sent) {
      if (output_of(f, config.node_id) == Output::kRawCommand) {
        replayed.push_back(f);
        if (opt.keep_commands) rep.commands.push_back({k, f});
      }
    }
    rep.replayed_commands += replayed.size();
    if (in_order) {
      for (std::size_t i = 0; i < replayed.size() && next_recorded < all_recorded.size(); ++i) {
        recorded.push_back(all_recorded[next_recorded++]);
      }
    }
    compare(k, recorded, replayed);
  }
  rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (; idx < items.size(); ++idx) {
    if (items[idx].out == Output::kNone) {
      ++rep.after_last_tick;
    } else {
      ++rep.recorded_outputs;
    }
  }
  if (!target.finish(rep.fc, error)) return std::nullopt;
  for (const can::RxCounters* c : {&sensors.counters(), &truth.counters()}) {
    rep.incomplete_snapshots += c->incomplete_snapshot;
    rep.lost_frames += c->lost;
  }
  // The shadow pair takes its snapshots each tick, as the task does: "overwritten" counts a set
  // replaced before its tick ran (two sets in one tick), not every set of a clean trace.
  rep.overwritten_snapshots = sensors.counters().overwritten + truth.counters().overwritten;
  return rep;
}

std::string describe(const Divergence& d) {
  char head[160];
  std::snprintf(head, sizeof head, "tick %llu (t = %.6f s", static_cast<unsigned long long>(d.tick), d.t_s);
  std::string s = head;
  if (d.line != 0) s += ", trace line " + std::to_string(d.line);
  s += "): frame " + hex32(d.frame_id) + " " + d.field + ": ";
  if (d.field == "frame") {
    s += d.recorded_present ? "recorded, not replayed (the task sent no command)"
                            : "replayed, not recorded (the task sent a command the trace lacks)";
    return s;
  }
  char v[200];
  if (d.unit.empty()) {
    std::snprintf(v, sizeof v, "recorded %lld, replayed %lld", static_cast<long long>(d.recorded_lsb),
                  static_cast<long long>(d.replayed_lsb));
  } else {
    std::snprintf(v, sizeof v, "recorded %lld LSB (%.4f %s), replayed %lld LSB (%.4f %s), difference %lld LSB",
                  static_cast<long long>(d.recorded_lsb), d.recorded_value, d.unit.c_str(),
                  static_cast<long long>(d.replayed_lsb), d.replayed_value, d.unit.c_str(),
                  static_cast<long long>(d.replayed_lsb - d.recorded_lsb));
  }
  return s + v;
}

CommandComparison compare_commands(const std::vector<TickFrame>& a, const std::vector<TickFrame>& b,
                                   double omega_max, double tol) {
  CommandComparison c;
  std::size_t i = 0;
  std::size_t j = 0;
  const auto note = [&](const Divergence& d) {
    ++c.divergent;
    if (!c.first_divergence) c.first_divergence = d;
  };
  while (i < a.size() || j < b.size()) {
    const std::uint64_t k = i < a.size() && (j >= b.size() || a[i].tick <= b[j].tick) ? a[i].tick : b[j].tick;
    Divergence d;
    d.tick = k;
    d.t_s = static_cast<double>(k) * control::kTs_s;
    const bool ha = i < a.size() && a[i].tick == k;
    const bool hb = j < b.size() && b[j].tick == k;
    if (ha) ++c.compared;
    if (ha && hb) {
      d.frame_id = a[i].frame.id;
      if (same_command(a[i].frame, b[j].frame, omega_max, tol, d, c.max_difference_lsb)) {
        ++c.equal;
      } else {
        note(d);
      }
    } else {
      d.field = "frame";
      d.frame_id = ha ? a[i].frame.id : b[j].frame.id;
      d.recorded_present = ha;
      d.replayed_present = hb;
      note(d);
    }
    if (ha) ++i;
    if (hb) ++j;
  }
  return c;
}

}  // namespace windhover::tools
