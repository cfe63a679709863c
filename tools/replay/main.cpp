// windhover-replay: replays a CAN trace (candump -l / -L format) through the firmware's flight
// task offline and compares the rotor commands it sends with the recorded ones.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>

#include "tools/io/output_file.hpp"
#include "tools/runner/scenario.hpp"
#include "tools/io/weights_file.hpp"
#include "tools/replay/image_target.hpp"
#include "tools/replay/options.hpp"
#include "tools/replay/replay.hpp"
#include "tools/replay/trace_header.hpp"

namespace wt = windhover::tools;

namespace {

constexpr const char* kProgram = "windhover-replay";
constexpr int kExitMatch = 0;
constexpr int kExitDivergence = 1;
constexpr int kExitBadTrace = 2;

nlohmann::json cut_json(const wt::TraceFile& t) {
  if (!t.cut) return nullptr;
  return {{"line", t.cut->line}, {"column", t.cut->column}, {"text", t.locate(*t.cut)}};
}

int bad_trace(bool json, const std::string& message, const wt::TraceFile* t) {
  if (json) {
    nlohmann::json j = {{"match", false}, {"error", message}};
    if (t != nullptr) {
      nlohmann::json errs = nlohmann::json::array();
      for (const wt::CandumpError& e : t->errors) {
        errs.push_back({{"line", e.line}, {"column", e.column}, {"status", std::string(wt::to_string(e.status))},
                        {"reason", e.reason}, {"text", t->locate(e)}});
      }
      j["malformed_lines"] = t->error_count;
      j["errors"] = errs;
    }
    std::printf("%s\n", j.dump().c_str());
  }
  std::fprintf(stderr, "%s: %s\n", kProgram, message.c_str());
  return kExitBadTrace;
}

struct WeightsContext {
  const wt::EstimatorWeights* weights;
};
bool load_weights(windhover::app::FlightTask& task, void* ctx, std::string& error) {
  const auto* w = static_cast<const WeightsContext*>(ctx);
  return wt::apply_weights(*w->weights, task.estimator().bank(), error);
}

}  // namespace

int main(int argc, char** argv) {
  wt::ReplayToolOptions o;
  if (const wt::CliParse p = wt::parse_replay_options(argc, argv, o); !p.run) return wt::finish(p);
  const std::string& path = o.path;
  const bool parse_only = o.parse_only;
  const bool json = o.json;
  wt::ReplayOptions& opt = o.replay;
  const std::string& weights_path = o.weights_path;
  const std::string& plant_side_path = o.plant_side_path;
  const std::string& target = o.target;
  wt::QemuOptions& qemu = o.qemu;
  const std::string& image_path = o.image_path;
  const double tick_timeout_s = o.tick_timeout_s;
  const wt::ScenarioFlags& cli_flags = o.flags;
  const bool on_image = target != "host";
  if (on_image) {
    qemu.board = target == "cortex-m7" ? "mps2-an500" : "mps2-an386";
    qemu.image = !image_path.empty() ? image_path
                 : target == "cortex-m7" ? WINDHOVER_SOURCE_DIR "/build-cortex-m7/bin/windhover-fw.elf"
                                         : WINDHOVER_SOURCE_DIR "/build-cortex-m4f/bin/windhover-fw.elf";
    std::ifstream probe(qemu.image, std::ios::binary);
    if (!probe || std::filesystem::is_directory(qemu.image)) {
      std::fprintf(stderr, "%s: --image %s: no such image (build it: cmake --build --preset %s)\n", kProgram,
                   qemu.image.c_str(), target.c_str());
      return kExitBadTrace;
    }
    char magic[4] = {};
    if (!probe.read(magic, sizeof magic) || std::string(magic, sizeof magic) != "\x7f" "ELF") {
      std::fprintf(stderr, "%s: --image %s: not an ELF file\n", kProgram, qemu.image.c_str());
      return kExitBadTrace;
    }
  }

  wt::TraceFile trace;
  std::string error;
  if (!wt::read_trace_file(path, trace, error)) return bad_trace(json, error, nullptr);
  if (trace.error_count > 0) {
    for (const wt::CandumpError& e : trace.errors) std::fprintf(stderr, "%s\n", trace.locate(e).c_str());
    if (trace.error_count > trace.errors.size()) {
      std::fprintf(stderr, "(%zu more)\n", trace.error_count - trace.errors.size());
    }
    return bad_trace(json, path + ": " + std::to_string(trace.error_count) + " malformed line" +
                               (trace.error_count == 1 ? "" : "s") + "; first: " + trace.locate(trace.errors.front()),
                     &trace);
  }
  // The reader's reason says that the log was cut (candump_log.cpp): said once.
  if (trace.cut) std::fprintf(stderr, "%s: %s\n", kProgram, trace.locate(*trace.cut).c_str());
  if (trace.records.empty()) {
    return bad_trace(json, path + (trace.lines == 0 ? ": empty file" : ": no CAN frame in " + std::to_string(trace.lines) + " lines"),
                     &trace);
  }

  if (!plant_side_path.empty()) {
    const std::string partial = wt::partial_name(plant_side_path);  // renamed when complete
    std::ofstream out(partial, std::ios::out | std::ios::trunc);
    wt::CandumpWriter w(out);
    bool ok = static_cast<bool>(out);
    for (const std::string& c : trace.comments) ok = ok && w.write_comment(c);
    std::size_t kept = 0;
    for (const wt::TraceRecord& r : trace.records) {
      if (wt::is_node_output(r.rec, windhover::app::FlightConfig{}.node_id)) continue;
      ok = ok && w.write(r.rec);
      ++kept;
    }
    out.close();
    std::string why = plant_side_path + ": write error";
    if (!ok || out.fail()) {
      wt::discard_file(partial, plant_side_path);
    } else if (wt::publish_file(partial, plant_side_path, why)) {
      why.clear();
    }
    if (!why.empty()) {
      std::fprintf(stderr, "%s: cannot write --plant-side %s\n", kProgram, why.c_str());
      return kExitBadTrace;
    }
    std::fprintf(stderr, "%s: %zu of %zu frames written to %s\n", kProgram, kept, trace.records.size(),
                 plant_side_path.c_str());
    return kExitMatch;
  }

  if (parse_only) {
    const wt::TraceCounts c = wt::count_frames(trace);
    if (json) {
      nlohmann::json j;
      j["valid"] = true;
      j["lines"] = trace.lines;
      j["frames"] = c.all.total();
      j["by_kind"] = wt::to_json(c.all);
      j["by_iface"] = nlohmann::json::object();
      for (const auto& [name, k] : c.by_iface) j["by_iface"][name] = wt::to_json(k);
      j["comments"] = trace.comments.size();
      j["cut"] = cut_json(trace);
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%s: %zu lines, %llu frames: standard %llu, extended %llu, remote %llu, error %llu, fd %llu\n",
                  path.c_str(), trace.lines, static_cast<unsigned long long>(c.all.total()),
                  static_cast<unsigned long long>(c.all.standard), static_cast<unsigned long long>(c.all.extended),
                  static_cast<unsigned long long>(c.all.remote), static_cast<unsigned long long>(c.all.error),
                  static_cast<unsigned long long>(c.all.fd));
      for (const auto& [name, k] : c.by_iface) {
        std::printf("  %-15s %llu frames: standard %llu, extended %llu, remote %llu, error %llu, fd %llu\n",
                    name.c_str(), static_cast<unsigned long long>(k.total()),
                    static_cast<unsigned long long>(k.standard), static_cast<unsigned long long>(k.extended),
                    static_cast<unsigned long long>(k.remote), static_cast<unsigned long long>(k.error),
                    static_cast<unsigned long long>(k.fd));
      }
      if (trace.cut) std::printf("  cut: %s\n", trace.locate(*trace.cut).c_str());
    }
    return kExitMatch;
  }

  // The scenario: defaults, then the trace's header, then the flags given on the command line.
  wt::ScenarioFlags flags;
  bool header = false;
  if (!wt::read_trace_header(trace.comments, flags, header, error)) {
    return bad_trace(json, path + ": " + error, nullptr);
  }
  if (o.is_given("--trajectory")) flags.trajectory = cli_flags.trajectory;
  if (o.is_given("--payload")) flags.payload = cli_flags.payload;
  if (o.is_given("--wind")) flags.wind = cli_flags.wind;
  if (o.is_given("--estimator")) flags.estimator = cli_flags.estimator;
  if (o.is_given("--esc")) flags.esc = cli_flags.esc;
  if (o.is_given("--seed")) flags.seed = cli_flags.seed;
  if (o.is_given("--duration")) flags.duration_s = cli_flags.duration_s;
  const wt::Scenario sc = wt::to_scenario(flags);
  if (!header) std::fprintf(stderr, "%s: %s has no '# windhover-trace' header; using the flags\n", kProgram, path.c_str());

  wt::EstimatorWeights weights;
  WeightsContext ctx{&weights};
  if (!weights_path.empty()) {
    if (sc.estimator != windhover::estimation::Mode::kNeuro) {
      std::fprintf(stderr, "%s: --weights needs --estimator neuro\n", kProgram);
      return kExitBadTrace;
    }
    if (!wt::read_weights_file(weights_path, weights, error)) {
      std::fprintf(stderr, "%s: --weights %s\n", kProgram, error.c_str());
      return kExitBadTrace;
    }
  }
  const windhover::app::FlightConfig config = wt::flight_config(sc);
  opt.keep_commands = on_image;
  const auto host = wt::replay_trace(trace, config, opt, error, weights_path.empty() ? nullptr : &load_weights, &ctx);
  if (!host) return bad_trace(json, path + ": " + error, nullptr);
  if (host->compared == 0 && !host->first_divergence) {
    return bad_trace(json, path + ": no recorded RawCommand in the time window: nothing compared", nullptr);
  }
  // On an image target the report is the image's; the host's replay is compared with it.
  std::optional<wt::ReplayReport> image;
  std::optional<wt::ImageTarget> image_target;
  wt::CommandComparison image_vs_host;
  if (on_image) {
    image_target.emplace(config, qemu, tick_timeout_s);
    std::fprintf(stderr, "%s: replaying %s through %s in QEMU (%s)\n", kProgram, path.c_str(), qemu.image.c_str(),
                 qemu.board.c_str());
    image = wt::replay_trace(trace, config, opt, *image_target, error);
    if (!image) return bad_trace(json, path + ": --target " + target + ": " + error, nullptr);
    image_vs_host = wt::compare_commands(image->commands, host->commands, config.vehicle.omega_max_radps,
                                         opt.tolerance_radps);
  }
  const wt::ReplayReport& r = on_image ? *image : *host;

  if (json) {
    nlohmann::json j = wt::to_json(r);
    j["trace"] = {{"path", path}, {"lines", trace.lines}, {"header", header}, {"cut", cut_json(trace)}};
    j["scenario"] = {{"trajectory", flags.trajectory}, {"estimator", flags.estimator},
                     {"esc", flags.esc}, {"seed", flags.seed}};
    j["tolerance_radps"] = opt.tolerance_radps;
    j["target"] = target;
    if (on_image) {
      nlohmann::json img = {{"path", qemu.image}, {"board", qemu.board},
                            {"wall_s", image_target->wall_time_s()},
                            {"undelivered_error_frames", image_target->undelivered_error_frames()},
                            {"largest_burst", image_target->largest_burst()}};
      img["counters"] = image_target->image_counters();
      j["image"] = img;
      nlohmann::json h = wt::to_json(*host);
      j["host"] = {{"match", h["match"]}, {"compared", h["compared"]}, {"equal", h["equal"]},
                   {"divergent", h["divergent"]}, {"max_difference_lsb", h["max_difference_lsb"]},
                   {"first_divergence", h["first_divergence"]}, {"wall_s", h["wall_s"]}};
      j["image_vs_host"] = wt::to_json(image_vs_host);
    }
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("%s: %s on %s: %llu ticks (%llu..%llu), %llu frames replayed, estimator %s\n", kProgram,
                path.c_str(), r.iface.c_str(), static_cast<unsigned long long>(r.ticks),
                static_cast<unsigned long long>(r.first_tick), static_cast<unsigned long long>(r.last_tick),
                static_cast<unsigned long long>(r.frames), flags.estimator.c_str());
    std::printf("  RawCommands: %llu compared, %llu equal, %llu divergent -> %s\n",
                static_cast<unsigned long long>(r.compared), static_cast<unsigned long long>(r.equal),
                static_cast<unsigned long long>(r.divergent), r.match() ? "MATCH" : "DIVERGENCE");
    if (r.first_divergence) std::printf("  first divergence: %s\n", wt::describe(*r.first_divergence).c_str());
    std::printf("  anomalies: %llu frames refused", static_cast<unsigned long long>(r.refused_total));
    for (const auto& [why, n] : r.refused_by_reason) std::printf(", %s %llu", why.c_str(), static_cast<unsigned long long>(n));
    std::printf("; %llu ticks without a snapshot, %llu incomplete snapshots, %llu timestamps backwards\n",
                static_cast<unsigned long long>(r.fc.missed_snapshots),
                static_cast<unsigned long long>(r.incomplete_snapshots),
                static_cast<unsigned long long>(r.timestamps_backwards));
    for (const wt::RefusedFrame& f : r.refused) {
      std::printf("    refused: line %zu, tick %llu, 0x%03X: %s\n", f.line, static_cast<unsigned long long>(f.tick),
                  f.id, f.reason.c_str());
    }
    std::printf("  skipped: %llu CAN FD, %llu on other interfaces; %.3f s wall, %.0f ticks/s\n",
                static_cast<unsigned long long>(r.skipped_fd), static_cast<unsigned long long>(r.skipped_other_iface),
                r.wall_s, r.wall_s > 0 ? static_cast<double>(r.ticks) / r.wall_s : 0.0);
    if (on_image) {
      std::printf("  target %s (%s, %s): %.1f s wall; the image against the recording above\n", target.c_str(),
                  qemu.board.c_str(), qemu.image.c_str(), image_target->wall_time_s());
      std::printf("  host replay: %llu compared, %llu equal, %llu divergent -> %s\n",
                  static_cast<unsigned long long>(host->compared), static_cast<unsigned long long>(host->equal),
                  static_cast<unsigned long long>(host->divergent), host->match() ? "MATCH" : "DIVERGENCE");
      if (host->first_divergence) {
        std::printf("    first divergence: %s\n", wt::describe(*host->first_divergence).c_str());
      }
      std::printf("  image against host: %llu compared, %llu equal, %llu divergent, largest difference %lld LSB\n",
                  static_cast<unsigned long long>(image_vs_host.compared),
                  static_cast<unsigned long long>(image_vs_host.equal),
                  static_cast<unsigned long long>(image_vs_host.divergent),
                  static_cast<long long>(image_vs_host.max_difference_lsb));
      if (image_vs_host.first_divergence) {
        std::printf("    first divergence (recorded = image, replayed = host): %s\n",
                    wt::describe(*image_vs_host.first_divergence).c_str());
      }
      if (image_target->undelivered_error_frames() != 0) {
        std::printf("  %llu error frames not delivered to the image (SLCAN cannot carry them)\n",
                    static_cast<unsigned long long>(image_target->undelivered_error_frames()));
      }
    }
  }
  if (!wt::stdout_ok("windhover-replay")) return kExitBadTrace;
  return r.match() ? kExitMatch : kExitDivergence;
}
