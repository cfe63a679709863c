#include "tools/pil/options.hpp"

#include <CLI/CLI.hpp>

#include "tools/lib/cli/checks.hpp"

#include "tools/lib/cli/scenario_cli.hpp"

namespace windhover::tools {

CliParse parse_pil_options(int argc, const char* const* argv, const std::string& default_image, PilOptions& o) {
  CLI::App app{"windhover-pil: processor-in-the-loop flight (plant here, firmware image in QEMU, "
               "CAN frames as SLCAN over the emulated UART, lockstep)"};
  ScenarioFlags flags;
  add_scenario_flags(app, flags);
  QemuOptions& qemu = o.qemu;
  qemu.image = default_image;
  app.add_option("--image", qemu.image, "the firmware image (cmake --build --preset cortex-m7)")
      ->capture_default_str();
  app.add_option("--qemu", qemu.qemu, "the QEMU system emulator")->capture_default_str();
  app.add_option("--board", qemu.board, "QEMU machine: mps2-an500 (Cortex-M7) or mps2-an386 (Cortex-M4F)")
      ->check(CLI::IsMember({"mps2-an500", "mps2-an386"}))
      ->capture_default_str();
  app.add_option("--icount", qemu.icount_shift,
                 "run QEMU with -icount shift=N (virtual time from instruction counts, 2^N ns each): "
                 "sleep=off in lockstep, which needs no clock, so this only changes speed; sleep=on "
                 "with --realtime, so that an idle guest's clock follows the host's")
      ->transform(int_range(0, 10));
  app.add_flag("--icount-align", qemu.icount_align,
               "with --realtime and --icount: align=on (QEMU holds back a guest that runs ahead of "
               "the host)");
  app.add_flag("--realtime", o.realtime,
               "real time instead of lockstep: the image in timer mode (one control step per 10 ms "
               "SysTick), the plant on the host's clock locked to the image's ticks, taking the "
               "latest rotor command at each period (docs/timing.md, \"Real-time PIL\")");
  app.add_option("--plant-phase", o.plant_phase,
                 "with --realtime: where in the image's period the plant takes the latest command "
                 "and sends the next sensor frames, as a fraction of Ts after the SysTick interrupt")
      ->check(finite_range(0.05, 0.95))
      ->capture_default_str();
  app.add_option("--time-scale", o.time_scale,
                 "with --realtime: run the wall clock F times slower than the flight (the image's "
                 "SysTick and the plant's periods F x 10 ms; the flight still computes with Ts): "
                 "1 is real time")
      ->transform(int_range(1, 100))
      ->capture_default_str();
  app.add_flag("--compare-lockstep", o.compare_lockstep,
               "with --realtime: also fly the lockstep PIL run of the same flags and report the "
               "metrics' and rotor commands' differences");
  app.add_option("--ticks-csv", o.ticks_csv_path,
                 "write one row per SysTick tick (stamped latencies, host arrival times) to FILE; "
                 "with --realtime (tools/scripts/pil/realtime_figures.py plots it)");
  app.add_option("--tick-timeout", o.tick_timeout_s, "seconds to wait for the image's answer to one tick")
      ->check(finite_range(0.1, 600.0))
      ->capture_default_str();
  app.add_option("--trace", o.trace_path, "write the bus traffic as a candump log to FILE");
  app.add_flag("--compare-sitl", o.compare,
               "also fly windhover-sim's flight of the same flags and report the first tick where "
               "a rotor command differs");
  app.add_flag("--json", o.json, "print one JSON summary object on stdout");
  app.add_flag("--verbose", o.verbose, "when the image fails, print QEMU's output too (otherwise one line)");
  for (const char* flag : {"--trace", "--image", "--qemu", "--ticks-csv"}) app.get_option(flag)->check(file_name());
  CliParse p = parse_cli(app, argc, argv);
  if (!p.run) return p;
  // (checked here, not with CLI11's needs(), whose "Needs:" would stand in --help's type column)
  if (!o.realtime) {
    for (const char* flag : {"--plant-phase", "--time-scale", "--compare-lockstep", "--ticks-csv", "--icount-align"}) {
      if (app.count(flag) != 0) return cli_error(2, std::string("windhover-pil: ") + flag + " needs --realtime");
    }
  }
  if (o.qemu.icount_align && o.qemu.icount_shift < 0) {
    return cli_error(2, "windhover-pil: --icount-align needs --icount");
  }
  o.qemu.icount_sleep = o.realtime;
  if (p.run) o.scenario = to_scenario(flags);
  o.scenario_path = flags.scenario_file;
  return p;
}

}  // namespace windhover::tools
