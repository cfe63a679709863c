#include "tools/lib/replay/replay_report.hpp"

#include <nlohmann/json.hpp>

#include <fstream>

#include "tools/lib/io/candump_log.hpp"
#include "tools/lib/io/output_file.hpp"
#include "tools/lib/pil/qemu_process.hpp"
#include "tools/lib/replay/image_target.hpp"

namespace windhover::tools {

nlohmann::json to_json(const KindCounts& c) {
  return {{"standard", c.standard}, {"extended", c.extended}, {"remote", c.remote},
          {"error", c.error},       {"fd", c.fd},             {"total", c.total()}};
}

namespace {
nlohmann::json divergence_json(const Divergence& d) {
  nlohmann::json fd = {{"tick", d.tick}, {"t_s", d.t_s}, {"frame_id", hex32(d.frame_id)},
                       {"field", d.field}, {"text", describe(d)}};
  fd["line"] = d.line == 0 ? nlohmann::json(nullptr) : nlohmann::json(d.line);
  if (d.field == "frame") {
    fd["recorded"] = d.recorded_present;
    fd["replayed"] = d.replayed_present;
  } else {
    fd["recorded"] = {{"lsb", d.recorded_lsb}};
    fd["replayed"] = {{"lsb", d.replayed_lsb}};
    if (!d.unit.empty()) {
      fd["recorded"]["value"] = d.recorded_value;
      fd["replayed"]["value"] = d.replayed_value;
      fd["unit"] = d.unit;
    }
  }
  return fd;
}
}  // namespace

nlohmann::json to_json(const CommandComparison& c) {
  return {{"match", c.divergent == 0 && c.compared > 0},
          {"compared", c.compared},
          {"equal", c.equal},
          {"divergent", c.divergent},
          {"max_difference_lsb", c.max_difference_lsb},
          {"first_divergence", c.first_divergence ? divergence_json(*c.first_divergence) : nlohmann::json(nullptr)}};
}

nlohmann::json to_json(const ReplayReport& r) {
  nlohmann::json j;
  j["match"] = r.match();
  j["iface"] = r.iface;
  j["ticks"] = r.ticks;
  j["frames"] = r.frames;
  j["recorded_commands"] = r.recorded_commands;
  j["replayed_commands"] = r.replayed_commands;
  j["compared"] = r.compared;
  j["equal"] = r.equal;
  j["divergent"] = r.divergent;
  j["max_difference_lsb"] = r.max_difference_lsb;
  j["first_divergence"] = r.first_divergence ? divergence_json(*r.first_divergence) : nlohmann::json(nullptr);
  nlohmann::json refused = nlohmann::json::array();
  for (const RefusedFrame& f : r.refused) {
    char id[8];
    std::snprintf(id, sizeof id, "0x%03X", f.id);
    refused.push_back({{"line", f.line}, {"tick", f.tick}, {"id", id}, {"reason", f.reason}});
  }
  j["anomalies"] = {{"refused", r.refused_total},
                    {"refused_by_reason", r.refused_by_reason},
                    {"refused_frames", refused},
                    {"missed_snapshots", r.fc.missed_snapshots},
                    {"incomplete_snapshots", r.incomplete_snapshots},
                    {"lost_frames", r.lost_frames},
                    {"overwritten_snapshots", r.overwritten_snapshots},
                    {"timestamps_backwards", r.timestamps_backwards},
                    {"foreign_frames", r.foreign_frames}};
  j["skipped"] = {{"fd", r.skipped_fd},
                  {"other_iface", r.skipped_other_iface},
                  {"after_last_tick", r.after_last_tick}};
  j["wall_s"] = r.wall_s;
  j["ticks_per_s"] = r.wall_s > 0 ? static_cast<double>(r.ticks) / r.wall_s : 0.0;
  return j;
}

namespace {

nlohmann::json cut_json(const TraceFile& t) {
  if (!t.cut) return nullptr;
  return {{"line", t.cut->line}, {"column", t.cut->column}, {"text", t.locate(*t.cut)}};
}

}  // namespace

void print_bad_trace(bool json, const char* program, const std::string& message, const TraceFile* t) {
  if (json) {
    nlohmann::json j = {{"match", false}, {"error", message}};
    if (t != nullptr) {
      nlohmann::json errs = nlohmann::json::array();
      for (const CandumpError& e : t->errors) {
        errs.push_back({{"line", e.line}, {"column", e.column}, {"status", std::string(to_string(e.status))},
                        {"reason", e.reason}, {"text", t->locate(e)}});
      }
      j["malformed_lines"] = t->error_count;
      j["errors"] = errs;
    }
    std::printf("%s\n", j.dump().c_str());
  }
  std::fprintf(stderr, "%s: %s\n", program, message.c_str());
}

nlohmann::json parse_only_json(const TraceFile& trace) {
  const TraceCounts c = count_frames(trace);
  nlohmann::json j;
  j["valid"] = true;
  j["lines"] = trace.lines;
  j["frames"] = c.all.total();
  j["by_kind"] = to_json(c.all);
  j["by_iface"] = nlohmann::json::object();
  for (const auto& [name, k] : c.by_iface) j["by_iface"][name] = to_json(k);
  j["comments"] = trace.comments.size();
  j["cut"] = cut_json(trace);
  return j;
}

void print_parse_only(std::FILE* out, const std::string& path, const TraceFile& trace) {
  const TraceCounts c = count_frames(trace);
  std::fprintf(out, "%s: %zu lines, %llu frames: standard %llu, extended %llu, remote %llu, error %llu, fd %llu\n",
              path.c_str(), trace.lines, static_cast<unsigned long long>(c.all.total()),
              static_cast<unsigned long long>(c.all.standard), static_cast<unsigned long long>(c.all.extended),
              static_cast<unsigned long long>(c.all.remote), static_cast<unsigned long long>(c.all.error),
              static_cast<unsigned long long>(c.all.fd));
  for (const auto& [name, k] : c.by_iface) {
    std::fprintf(out, "  %-15s %llu frames: standard %llu, extended %llu, remote %llu, error %llu, fd %llu\n",
                name.c_str(), static_cast<unsigned long long>(k.total()),
                static_cast<unsigned long long>(k.standard), static_cast<unsigned long long>(k.extended),
                static_cast<unsigned long long>(k.remote), static_cast<unsigned long long>(k.error),
                static_cast<unsigned long long>(k.fd));
  }
  if (trace.cut) std::fprintf(out, "  cut: %s\n", trace.locate(*trace.cut).c_str());
}

bool write_plant_side(const TraceFile& trace, const std::string& path, std::uint8_t node_id, std::size_t& kept,
                      std::string& error) {
  const std::string partial = partial_name(path);  // renamed when complete
  std::ofstream out(partial, std::ios::out | std::ios::trunc);
  CandumpWriter w(out);
  bool ok = static_cast<bool>(out);
  for (const std::string& c : trace.comments) ok = ok && w.write_comment(c);
  kept = 0;
  for (const TraceRecord& r : trace.records) {
    if (is_node_output(r.rec, node_id)) continue;
    ok = ok && w.write(r.rec);
    ++kept;
  }
  out.close();
  error = path + ": write error";
  if (!ok || out.fail()) {
    discard_file(partial, path);
  } else if (publish_file(partial, path, error)) {
    error.clear();
  }
  return error.empty();
}

nlohmann::json replay_json(const ReplayOutcome& o) {
  const ReplayReport& r = o.report;
  nlohmann::json j = to_json(r);
  j["trace"] = {{"path", o.path}, {"lines", o.trace.lines}, {"header", o.header}, {"cut", cut_json(o.trace)}};
  j["scenario"] = {{"trajectory", o.trajectory}, {"estimator", o.estimator}, {"esc", o.esc}, {"seed", o.seed}};
  j["tolerance_radps"] = o.tolerance_radps;
  j["target"] = o.target;
  if (o.image != nullptr) {
    nlohmann::json img = {{"path", o.qemu->image}, {"board", o.qemu->board},
                          {"wall_s", o.image->wall_time_s()},
                          {"undelivered_error_frames", o.image->undelivered_error_frames()},
                          {"largest_burst", o.image->largest_burst()}};
    img["counters"] = o.image->image_counters();
    j["image"] = img;
    nlohmann::json h = to_json(o.host);
    j["host"] = {{"match", h["match"]}, {"compared", h["compared"]}, {"equal", h["equal"]},
                 {"divergent", h["divergent"]}, {"max_difference_lsb", h["max_difference_lsb"]},
                 {"first_divergence", h["first_divergence"]}, {"wall_s", h["wall_s"]}};
    j["image_vs_host"] = to_json(*o.image_vs_host);
  }
  return j;
}

void print_replay(std::FILE* out, const ReplayOutcome& o) {
  const ReplayReport& r = o.report;
  std::fprintf(out, "%s: %s on %s: %llu ticks (%llu..%llu), %llu frames replayed, estimator %s\n", "windhover-replay",
              o.path.c_str(), r.iface.c_str(), static_cast<unsigned long long>(r.ticks),
              static_cast<unsigned long long>(r.first_tick), static_cast<unsigned long long>(r.last_tick),
              static_cast<unsigned long long>(r.frames), o.estimator.c_str());
  std::fprintf(out, "  RawCommands: %llu compared, %llu equal, %llu divergent -> %s\n",
              static_cast<unsigned long long>(r.compared), static_cast<unsigned long long>(r.equal),
              static_cast<unsigned long long>(r.divergent), r.match() ? "MATCH" : "DIVERGENCE");
  if (r.first_divergence) std::fprintf(out, "  first divergence: %s\n", describe(*r.first_divergence).c_str());
  std::fprintf(out, "  anomalies: %llu frames refused", static_cast<unsigned long long>(r.refused_total));
  for (const auto& [why, n] : r.refused_by_reason) std::fprintf(out, ", %s %llu", why.c_str(), static_cast<unsigned long long>(n));
  std::fprintf(out, "; %llu ticks without a snapshot, %llu incomplete snapshots, %llu timestamps backwards",
              static_cast<unsigned long long>(r.fc.missed_snapshots),
              static_cast<unsigned long long>(r.incomplete_snapshots),
              static_cast<unsigned long long>(r.timestamps_backwards));
  // Every counter of the JSON's "anomalies" that is not zero (a clean trace shows none of these).
  if (r.lost_frames != 0) std::fprintf(out, ", %llu lost frames", static_cast<unsigned long long>(r.lost_frames));
  if (r.overwritten_snapshots != 0) {
    std::fprintf(out, ", %llu overwritten snapshots", static_cast<unsigned long long>(r.overwritten_snapshots));
  }
  if (r.foreign_frames != 0) std::fprintf(out, ", %llu foreign frames", static_cast<unsigned long long>(r.foreign_frames));
  std::fprintf(out, "\n");
  for (const RefusedFrame& f : r.refused) {
    std::fprintf(out, "    refused: line %zu, tick %llu, 0x%03X: %s\n", f.line, static_cast<unsigned long long>(f.tick),
                f.id, f.reason.c_str());
  }
  std::fprintf(out, "  skipped: %llu CAN FD, %llu on other interfaces; %.3f s wall, %.0f ticks/s\n",
              static_cast<unsigned long long>(r.skipped_fd), static_cast<unsigned long long>(r.skipped_other_iface),
              r.wall_s, r.wall_s > 0 ? static_cast<double>(r.ticks) / r.wall_s : 0.0);
  if (o.image != nullptr) {
    std::fprintf(out, "  target %s (%s, %s): %.1f s wall; the image against the recording above\n", o.target.c_str(),
                o.qemu->board.c_str(), o.qemu->image.c_str(), o.image->wall_time_s());
    std::fprintf(out, "  host replay: %llu compared, %llu equal, %llu divergent -> %s\n",
                static_cast<unsigned long long>(o.host.compared), static_cast<unsigned long long>(o.host.equal),
                static_cast<unsigned long long>(o.host.divergent), o.host.match() ? "MATCH" : "DIVERGENCE");
    if (o.host.first_divergence) {
      std::fprintf(out, "    first divergence: %s\n", describe(*o.host.first_divergence).c_str());
    }
    std::fprintf(out, "  image against host: %llu compared, %llu equal, %llu divergent, largest difference %lld LSB\n",
                static_cast<unsigned long long>(o.image_vs_host->compared),
                static_cast<unsigned long long>(o.image_vs_host->equal),
                static_cast<unsigned long long>(o.image_vs_host->divergent),
                static_cast<long long>(o.image_vs_host->max_difference_lsb));
    if (o.image_vs_host->first_divergence) {
      std::fprintf(out, "    first divergence (recorded = image, replayed = host): %s\n",
                  describe(*o.image_vs_host->first_divergence).c_str());
    }
    if (o.image->undelivered_error_frames() != 0) {
      std::fprintf(out, "  %llu error frames not delivered to the image (SLCAN cannot carry them)\n",
                  static_cast<unsigned long long>(o.image->undelivered_error_frames()));
    }
  }
}

void print_parse_only_json(std::FILE* out, const TraceFile& trace) {
  std::fprintf(out, "%s\n", parse_only_json(trace).dump().c_str());
}

void print_replay_json(std::FILE* out, const ReplayOutcome& o) {
  std::fprintf(out, "%s\n", replay_json(o).dump().c_str());
}

}  // namespace windhover::tools
