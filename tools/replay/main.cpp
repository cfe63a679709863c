// windhover-replay: replays a CAN trace (candump -l / -L format) through the firmware's flight
// task offline and compares the rotor commands it sends with the recorded ones.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>

#include "tools/io/output_file.hpp"
#include "tools/runner/scenario.hpp"
#include "tools/cli/scenario_cli.hpp"
#include "tools/io/weights_file.hpp"
#include "tools/replay/image_target.hpp"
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
  CLI::App app{"windhover-replay: replay a CAN trace (candump -l/-L format, e.g. windhover-sim --trace) "
               "through the firmware's flight task, offline and as fast as it runs, and compare every "
               "RawCommand it sends with the recorded one. Exit 0: match; 1: divergence; 2: bad input (a "
               "malformed, missing or empty trace, bad arguments) or a --target image that cannot run. "
               "The scenario (trajectory, estimator, esc, seed) comes from the trace's "
               "'# windhover-trace' header; flags given here override it."};
  std::string path;
  bool parse_only = false;
  bool json = false;
  wt::ReplayOptions opt;
  std::string weights_path;
  std::string plant_side_path;
  wt::ScenarioFlags cli_flags;
  app.add_option("TRACE", path, "the trace file")->required();
  app.add_flag("--parse-only", parse_only,
               "only validate the file: frame counts by kind and interface, every malformed line");
  app.add_flag("--json", json, "print one JSON object on stdout");
  app.add_option("--iface", opt.iface,
                 "replay the frames of this interface (default: the one carrying the first sensor frame)");
  app.add_option("--from", opt.from_s, "compare commands from this trace time on [s]")
      ->check(wt::finite_range(0.0, 1e9));
  app.add_option("--to", opt.to_s, "compare commands up to this trace time, and stop there [s]")
      ->check(wt::finite_range(0.0, 1e9));
  app.add_option("--tolerance", opt.tolerance_radps,
                 "accept a command value within this many rad/s of the recorded one (default 0: bit-exact)")
      ->check(wt::finite_range(0.0, 1e6));
  app.add_option("--weights", weights_path,
                 "start the neuro estimators from this weights file, as the recorded flight did");
  std::string ticks = "time";
  app.add_option("--ticks", ticks,
                 "how a frame's tick is found: time (round((t - t0) / 10 ms), the default) or snapshot "
                 "(each sensor snapshot opens the next tick: for lockstep flights recorded on vcan, whose "
                 "timestamps are not on the 10 ms grid)")
      ->check(CLI::IsMember({"time", "snapshot"}))
      ->capture_default_str();
  app.add_option("--plant-side", plant_side_path,
                 "write the trace without the flight controller's own frames (its comments kept) to "
                 "FILE, for canplayer to play into a live windhover-fc, and exit");
  std::string target = "host";
  wt::QemuOptions qemu;
  double tick_timeout_s = 10.0;
  app.add_option("--target", target,
                 "where the flight task runs: host (this build), or cortex-m7 / cortex-m4f (the flight "
                 "image in QEMU, fed the same frames over its SLCAN link; the host replay runs as well and "
                 "the report compares the image with the recording and with the host)")
      ->check(CLI::IsMember({"host", "cortex-m7", "cortex-m4f"}))
      ->capture_default_str();
  std::string image_path;
  app.add_option("--image", image_path,
                 "the flight image for --target (default: build-cortex-m7/bin/windhover-fw.elf, or "
                 "build-cortex-m4f/... for cortex-m4f, in the source tree)");
  app.add_option("--qemu", qemu.qemu, "the QEMU system emulator for --target")->capture_default_str();
  app.add_option("--tick-timeout", tick_timeout_s, "seconds to wait for the image's answer to one tick")
      ->check(wt::finite_range(0.1, 600.0))
      ->capture_default_str();
  wt::add_scenario_flags(app, cli_flags);
  for (const char* flag : {"--weights", "--plant-side", "--image"}) app.get_option(flag)->check(wt::file_name());
  // Bad arguments exit 2 like a bad trace (CLI11's own codes are 100 and up); --help exits 0.
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitBadTrace;
  }
  // The header names the flight by the single flags; a scenario file (vehicle, gains, paths)
  // would be silently dropped by the header merge below, so it is refused rather than ignored.
  if (app.count("--scenario") != 0) {
    std::fprintf(stderr, "%s: --scenario: not supported here; the scenario comes from the trace's header and "
                         "the single flags (--trajectory, --estimator, ...)\n", kProgram);
    return kExitBadTrace;
  }
  const bool on_image = target != "host";
  if (!on_image && (app.count("--image") != 0 || app.count("--qemu") != 0 || app.count("--tick-timeout") != 0)) {
    std::fprintf(stderr, "%s: --image, --qemu and --tick-timeout need --target cortex-m7 or cortex-m4f\n",
                 kProgram);
    return kExitBadTrace;
  }
  if (on_image && (parse_only || !plant_side_path.empty())) {
    std::fprintf(stderr, "%s: --target %s replays; it does not go with --parse-only or --plant-side\n",
                 kProgram, target.c_str());
    return kExitBadTrace;
  }
  if (on_image && !weights_path.empty()) {
    std::fprintf(stderr, "%s: --weights: the flight image cannot load weights (it starts its networks as "
                         "the flight did without --weights)\n", kProgram);
    return kExitBadTrace;
  }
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

  opt.ticks = ticks == "snapshot" ? wt::TickSource::kSnapshot : wt::TickSource::kTime;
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
  if (trace.cut) std::fprintf(stderr, "%s: %s (the log was cut)\n", kProgram, trace.locate(*trace.cut).c_str());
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
  if (app.count("--trajectory") != 0) flags.trajectory = cli_flags.trajectory;
  if (app.count("--payload") != 0) flags.payload = cli_flags.payload;
  if (app.count("--wind") != 0) flags.wind = cli_flags.wind;
  if (app.count("--estimator") != 0) flags.estimator = cli_flags.estimator;
  if (app.count("--esc") != 0) flags.esc = cli_flags.esc;
  if (app.count("--seed") != 0) flags.seed = cli_flags.seed;
  if (app.count("--duration") != 0) flags.duration_s = cli_flags.duration_s;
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
