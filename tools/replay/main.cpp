// windhover-replay: replays a CAN trace (candump -l / -L format) through the firmware's flight
// task offline and compares the rotor commands it sends with the recorded ones; on --target
// cortex-m7/cortex-m4f also through the flight image in QEMU, compared with the host's replay.
// The report's printing is tools/lib/replay/replay_report.hpp.
#include <cstdio>
#include <optional>
#include <string>

#include "tools/lib/io/input_file.hpp"
#include "tools/lib/io/output_file.hpp"
#include "tools/lib/io/weights_file.hpp"
#include "tools/lib/pil/image_path.hpp"
#include "tools/lib/replay/image_target.hpp"
#include "tools/lib/replay/replay.hpp"
#include "tools/lib/replay/replay_report.hpp"
#include "tools/lib/io/trace_header.hpp"
#include "tools/lib/scenario/scenario.hpp"
#include "tools/replay/options.hpp"

namespace wt = windhover::tools;

namespace {

constexpr const char* kProgram = "windhover-replay";
constexpr int kExitMatch = 0;
constexpr int kExitDivergence = 1;
constexpr int kExitBadTrace = 2;

int fail(int code, const char* what, const std::string& why) {
  std::fprintf(stderr, "%s: %s%s\n", kProgram, what, why.c_str());
  return code;
}

bool load_weights(windhover::app::FlightTask& task, void* ctx, std::string& error) {
  return wt::apply_weights(*static_cast<const wt::EstimatorWeights*>(ctx), task.estimator().bank(), error);
}

}  // namespace

int main(int argc, char** argv) {
  wt::ReplayToolOptions o;
  if (const wt::CliParse p = wt::parse_replay_options(argc, argv, o); !p.run) return wt::finish(p);
  const std::string& path = o.path;
  const bool on_image = o.target != "host";
  wt::QemuOptions& qemu = o.qemu;
  if (on_image) {
    qemu.board = o.target == "cortex-m7" ? "mps2-an500" : "mps2-an386";
    qemu.image = !o.image_path.empty() ? o.image_path : wt::default_image_path(o.target, wt::ImageKind::kFlight);
    if (const std::string why = wt::image_problem(qemu.image, o.target); !why.empty()) {
      return fail(kExitBadTrace, "--image ", qemu.image + ": " + why);
    }
  }
  const auto bad_trace = [&](const std::string& message, const wt::TraceFile* t) {
    wt::print_bad_trace(o.json, kProgram, message, t);
    return kExitBadTrace;
  };

  wt::TraceFile trace;
  std::string error;
  if (!wt::check_output_paths({{"TRACE", path}, {"--weights", o.weights_path}}, {{"--plant-side", o.plant_side_path}}, error)) {
    return fail(kExitBadTrace, "cannot write ", error);
  }
  if (!wt::read_trace_file(path, trace, error)) return bad_trace(error, nullptr);
  if (trace.error_count > 0) {
    for (const wt::CandumpError& e : trace.errors) {
      if (o.verbose) std::fprintf(stderr, "%s\n", trace.locate(e).c_str());
    }
    if (o.verbose && trace.error_count > trace.errors.size()) {
      std::fprintf(stderr, "(%zu more)\n", trace.error_count - trace.errors.size());
    }
    return bad_trace(path + ": " + std::to_string(trace.error_count) + " malformed line" +
                         (trace.error_count == 1 ? "" : "s") + "; first: " + trace.locate(trace.errors.front()),
                     &trace);
  }
  if (trace.records.empty()) {
    return bad_trace(path + (trace.lines == 0 ? ": empty file" : ": no CAN frame in " + std::to_string(trace.lines) + " lines"),
                     &trace);
  }
  // The reader's reason says that the log was cut (candump_log.cpp): said once.
  if (trace.cut) std::fprintf(stderr, "%s: %s\n", kProgram, trace.locate(*trace.cut).c_str());

  if (!o.plant_side_path.empty()) {
    std::size_t kept = 0;
    if (!wt::write_plant_side(trace, o.plant_side_path, windhover::app::FlightConfig{}.node_id, kept, error)) {
      return fail(kExitBadTrace, "cannot write --plant-side ", error);
    }
    std::fprintf(stderr, "%s: %zu of %zu frames written to %s\n", kProgram, kept, trace.records.size(),
                 o.plant_side_path.c_str());
    return kExitMatch;
  }
  if (o.parse_only) {
    if (o.json) {
      wt::print_parse_only_json(stdout, trace);
    } else {
      wt::print_parse_only(stdout, path, trace);
    }
    return wt::stdout_ok(kProgram) ? kExitMatch : kExitBadTrace;
  }

  // The scenario: defaults, then the trace's header, then the flags given on the command line.
  wt::ScenarioFlags flags;
  bool header = false;
  if (!wt::read_trace_header(trace.comments, flags, header, error)) return bad_trace(path + ": " + error, nullptr);
  wt::override_given_flags(o, flags);
  const wt::Scenario sc = wt::to_scenario(flags);
  if (!header) std::fprintf(stderr, "%s: %s has no '# windhover-trace' header; using the flags\n", kProgram, path.c_str());

  wt::EstimatorWeights weights;
  if (!o.weights_path.empty()) {
    if (sc.estimator != windhover::estimation::Mode::kNeuro) return fail(kExitBadTrace, "--weights needs --estimator neuro", "");
    if (!wt::read_weights_file(o.weights_path, weights, error)) return fail(kExitBadTrace, "--weights ", error);
  }
  const windhover::app::FlightConfig config = wt::flight_config(sc);
  o.replay.keep_commands = on_image;
  const auto host = wt::replay_trace(trace, config, o.replay, error, o.weights_path.empty() ? nullptr : &load_weights,
                                     &weights);
  if (!host) return bad_trace(path + ": " + error, nullptr);
  if (host->compared == 0 && !host->first_divergence) {
    return bad_trace(path + ": no recorded RawCommand in the time window: nothing compared", nullptr);
  }
  // On an image target the report is the image's; the host's replay is compared with it.
  std::optional<wt::ReplayReport> image;
  std::optional<wt::ImageTarget> image_target;
  wt::CommandComparison image_vs_host;
  if (on_image) {
    image_target.emplace(config, qemu, o.tick_timeout_s);
    std::fprintf(stderr, "%s: replaying %s through %s in QEMU (%s)\n", kProgram, path.c_str(), qemu.image.c_str(),
                 qemu.board.c_str());
    image = wt::replay_trace(trace, config, o.replay, *image_target, error);
    if (!image) return bad_trace(path + ": --target " + o.target + ": " + error, nullptr);
    image_vs_host = wt::compare_commands(image->commands, host->commands, config.vehicle.omega_max_radps,
                                         o.replay.tolerance_radps);
  }
  const wt::ReplayReport& r = on_image ? *image : *host;
  const wt::ReplayOutcome outcome{path, trace, header, flags.trajectory, flags.estimator, flags.esc, flags.seed,
                                  o.replay.tolerance_radps, o.target, r, *host,
                                  on_image ? &qemu : nullptr, on_image ? &*image_target : nullptr,
                                  on_image ? &image_vs_host : nullptr};
  if (o.json) {
    wt::print_replay_json(stdout, outcome);
  } else {
    wt::print_replay(stdout, outcome);
  }
  if (!wt::stdout_ok(kProgram)) return kExitBadTrace;
  return r.match() ? kExitMatch : kExitDivergence;
}
