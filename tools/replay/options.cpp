#include "tools/replay/options.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>

namespace windhover::tools {

namespace {
constexpr const char* kProgram = "windhover-replay";
constexpr int kExitBadTrace = 2;
}  // namespace

bool ReplayToolOptions::is_given(const std::string& flag) const {
  return std::find(given.begin(), given.end(), flag) != given.end();
}

void override_given_flags(const ReplayToolOptions& o, ScenarioFlags& flags) {
  const ScenarioFlags& cli = o.flags;
  if (o.is_given("--trajectory")) flags.trajectory = cli.trajectory;
  if (o.is_given("--payload")) flags.payload = cli.payload;
  if (o.is_given("--wind")) flags.wind = cli.wind;
  if (o.is_given("--estimator")) flags.estimator = cli.estimator;
  if (o.is_given("--esc")) flags.esc = cli.esc;
  if (o.is_given("--seed")) flags.seed = cli.seed;
  if (o.is_given("--duration")) flags.duration_s = cli.duration_s;
}

CliParse parse_replay_options(int argc, const char* const* argv, ReplayToolOptions& o) {
  CLI::App app{"windhover-replay: replay a CAN trace (candump -l/-L format, e.g. windhover-sim --trace) "
               "through the firmware's flight task, offline and as fast as it runs, and compare every "
               "RawCommand it sends with the recorded one. Exit 0: match; 1: divergence; 2: bad input (a "
               "malformed, missing or empty trace, bad arguments) or a --target image that cannot run. "
               "The scenario (trajectory, estimator, esc, seed) comes from the trace's "
               "'# windhover-trace' header; flags given here override it."};
  ReplayOptions& opt = o.replay;
  app.add_option("TRACE", o.path, "the trace file")->required()->check(file_name());
  app.add_flag("--parse-only", o.parse_only,
               "only validate the file: frame counts by kind and interface, every malformed line");
  app.add_flag("--json", o.json, "print one JSON object on stdout");
  app.add_flag("--verbose", o.verbose, "a malformed trace: list its first 8 bad lines on stderr, not only the first");
  app.add_option("--iface", opt.iface,
                 "replay the frames of this interface (default: the one carrying the first sensor frame)");
  app.add_option("--from", opt.from_s, "compare commands from this trace time on [s]")
      ->check(finite_range(0.0, 1e9));
  app.add_option("--to", opt.to_s, "compare commands up to this trace time, and stop there [s]")
      ->check(finite_range(0.0, 1e9));
  app.add_option("--tolerance", opt.tolerance_radps,
                 "accept a command value within this many rad/s of the recorded one (default 0: bit-exact)")
      ->check(finite_range(0.0, 1e6));
  app.add_option("--weights", o.weights_path,
                 "start the neuro estimators from this weights file, as the recorded flight did");
  std::string ticks = "time";
  app.add_option("--ticks", ticks,
                 "how a frame's tick is found: time (round((t - t0) / 10 ms), the default) or snapshot "
                 "(each sensor snapshot opens the next tick: for lockstep flights recorded on vcan, whose "
                 "timestamps are not on the 10 ms grid)")
      ->check(CLI::IsMember({"time", "snapshot"}))
      ->capture_default_str();
  app.add_option("--plant-side", o.plant_side_path,
                 "write the trace without the flight controller's own frames (its comments kept) to "
                 "FILE, for canplayer to play into a live windhover-fc, and exit");
  app.add_option("--target", o.target,
                 "where the flight task runs: host (this build), or cortex-m7 / cortex-m4f (the flight "
                 "image in QEMU, fed the same frames over its SLCAN link; the host replay runs as well and "
                 "the report compares the image with the recording and with the host)")
      ->check(CLI::IsMember({"host", "cortex-m7", "cortex-m4f"}))
      ->capture_default_str();
  app.add_option("--image", o.image_path,
                 "the flight image for --target (default: build-cortex-m7/bin/windhover-fw.elf, or "
                 "build-cortex-m4f/... for cortex-m4f, beside this build)");
  app.add_option("--qemu", o.qemu.qemu, "the QEMU system emulator for --target")->capture_default_str();
  app.add_option("--tick-timeout", o.tick_timeout_s, "seconds to wait for the image's answer to one tick")
      ->check(finite_range(0.1, 600.0))
      ->capture_default_str();
  add_scenario_flags(app, o.flags);
  for (const char* flag : {"--weights", "--plant-side", "--image", "--qemu"}) app.get_option(flag)->check(file_name());
  app.get_option("--iface")->check(iface_name());
  // A refused command line exits with CLI11's code like every program's (docs/cli.md); a bad
  // file or contradicting flags exit 2, like a bad trace.
  CliParse p = parse_cli(app, argc, argv);
  if (!p.run) return p;
  for (const auto& [flag, option] : o.flags.options) {
    if (option->count() > 0) o.given.push_back(flag);
  }
  o.flags.options.clear();  // they belong to app
  // The header names the flight by the single flags; a scenario file (vehicle, gains, paths)
  // would be silently dropped by the header merge, so it is refused rather than ignored.
  if (app.count("--scenario") != 0) {
    return cli_error(kExitBadTrace, std::string(kProgram) +
                                        ": --scenario: not supported here; the scenario comes from the trace's "
                                        "header and the single flags (--trajectory, --estimator, ...)");
  }
  const bool on_image = o.target != "host";
  if (!on_image && (app.count("--image") != 0 || app.count("--qemu") != 0 || app.count("--tick-timeout") != 0)) {
    return cli_error(kExitBadTrace,
                     std::string(kProgram) + ": --image, --qemu and --tick-timeout need --target cortex-m7 or cortex-m4f");
  }
  if (on_image && (o.parse_only || !o.plant_side_path.empty())) {
    return cli_error(kExitBadTrace, std::string(kProgram) + ": --target " + o.target +
                                        " replays; it does not go with --parse-only or --plant-side");
  }
  if (on_image && !o.weights_path.empty()) {
    return cli_error(kExitBadTrace, std::string(kProgram) +
                                        ": --weights: the flight image cannot load weights (it starts its "
                                        "networks as the flight did without --weights)");
  }
  opt.ticks = ticks == "snapshot" ? TickSource::kSnapshot : TickSource::kTime;
  return p;
}

}  // namespace windhover::tools
