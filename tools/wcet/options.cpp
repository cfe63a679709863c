#include "tools/wcet/options.hpp"

#include <CLI/CLI.hpp>

#include "tools/lib/cli/checks.hpp"
#include "tools/lib/cli/scenario_cli.hpp"

namespace windhover::tools::wcet {

void add_target_flags(CLI::App& app, TargetOptions& opt) {
  app.add_option("--image", opt.image,
                 "cortex-m7: the windhover-wcet-image ELF (default: build-cortex-m7/bin/ beside this build)");
  app.add_option("--qemu", opt.qemu, "cortex-m7: the QEMU system emulator")->capture_default_str();
  app.add_option("--keep", opt.keep_dir, "cortex-m7: keep the stream, record and QEMU log files in DIR");
  app.add_option("--cpu-mhz", opt.cpu_mhz, "cortex-m7: clock of the time estimate [MHz]")
      ->check(finite_range(1.0, 10000.0))
      ->capture_default_str();
  app.add_option("--qemu-timeout", opt.qemu_timeout_s, "cortex-m7: kill QEMU after S seconds (an image that spins) [s]")
      ->check(finite_range(1.0, 86400.0))
      ->capture_default_str();
  app.add_option("--budget", opt.budget,
                 "cortex-m7: maximum instructions per tick; exit 1 naming every phase that exceeds it")
      ->check(finite_range(0.0, 1e12));
  app.add_option("--latency-budget", opt.latency_budget,
                 "cortex-m7: maximum instructions from a tick's start to its rotor command (the tick "
                 "without the learning after the command); exit 1 when a tick exceeds it")
      ->check(finite_range(0.0, 1e12));
  for (const char* flag : {"--image", "--qemu", "--keep"}) app.get_option(flag)->check(file_name());
}

CliParse parse_wcet_options(int argc, const char* const* argv, WcetOptions& o) {
  CLI::App app{"windhover-wcet: time the flight task for worst-case execution, tick by tick and "
               "stage by stage, over a recorded sensor stream that drives every estimator phase "
               "(collecting, each kind of offline-training unit, online learning, all mu trials "
               "rejected, protection resets and the fallback to nominal, missed snapshots)."};
  ScenarioFlags flags;
  flags.estimator = "neuro";
  flags.wind = "step";
  std::string episodes = "plain,stuck,reset";
  WorkSchedule sched;  // the flags' values; only the flags given override the scenario's schedule

  // The stream is recorded from lockstep flights in process: a sensor profile's messages and
  // the flight task on its EKF (stream.hpp).
  flags.sensor_flight = SensorFlight::kLockstep;
  add_scenario_flags(app, flags);
  app.add_option("--target", o.target, "host (monotonic clock) or cortex-m7 (the image in QEMU -icount)")
      ->check(CLI::IsMember({"host", "cortex-m7"}))
      ->capture_default_str();
  app.add_option("--ticks", o.ticks, "stream length: episodes of --duration are added until it has this many ticks "
                 "(default: 100000 on the host, 4500 = one plain, one stuck, one reset episode on cortex-m7)")
      ->transform(whole_number(1, 10'000'000))
      ->capture_default_str();
  app.add_option("--episodes", episodes,
                 "the cycle of episode kinds: plain, stuck (from 5 s all mu trials rejected), "
                 "reset (stuck + alternating altitude: divergence resets); stuck and reset act on "
                 "the snapshot frames: with --sensors mocap|gnss the default and only kind is plain")
      ->capture_default_str();
  app.add_flag("--json", o.json, "print one JSON object on stdout");
  app.add_flag("--cold-cache", o.cold, "host: evict the caches before every tick (slow: a pass over --evict-mib)");
  app.add_option("--evict-mib", o.evict_mib, "host: size of the eviction buffer [MiB], above the last-level cache")
      ->transform(whole_number(1, 4096))
      ->capture_default_str();
  app.add_option("--rt-priority", o.rt_priority, "host: SCHED_FIFO priority (0: do not ask)")
      ->transform(int_range(0, 99))
      ->capture_default_str();
  app.add_option("--cpu", o.cpu, "host: pin to this CPU (-1: do not pin; default: the last CPU)")
      ->transform(int_range(-1, 4095));
  app.add_option("--histogram", o.histogram_path, "write the per-tick costs as CSV (tick,cost,phase) to FILE");
  app.add_option("--stream-out", o.stream_out, "write the recorded stream (binary, for the Cortex-M7 image) to FILE");
  app.add_option("--callgrind-tick", o.callgrind_tick,
                 "host: run tick K alone under callgrind's collection, one dump per stage "
                 "(run inside valgrind --tool=callgrind --collect-atstart=no --instr-atstart=no; "
                 "tools/scripts/wcet/callgrind-tick.sh does it)")
      ->transform(whole_number(0, 10'000'000));
  for (const char* flag : {"--histogram", "--stream-out"}) app.get_option(flag)->check(file_name());
  app.add_option("--batch-units", sched.batch_units_per_tick,
                 "offline training units per tick, without packing (0: the bank's default, 4); overrides --schedule's")
      ->transform(int_range(0, 1000));
  app.add_option("--batch-rows", sched.batch.accumulate_rows,
                 "rows per accumulate unit, 1..50, row by row (0: 50 rows, one blocked update)")
      ->transform(int_range(0, 50));
  app.add_option("--batch-trial-rows", sched.batch.trial_rows, "rows per trial-error unit, 1..50 (0: 50)")
      ->transform(int_range(0, 50));
  app.add_option("--batch-factor-macs", sched.batch.factor_macs,
                 "multiply-adds per unit of a resumable LDL' factorisation (0: one unit, Eigen's LDLT)")
      ->transform(int_range(0, 10'000'000));
  app.add_option("--batch-tick-budget", sched.batch.tick_budget,
                 "packing: as many offline-training units per tick as fit this cost budget after the tick's "
                 "online learning (counted rows, multiply-adds and trials weighed in Cortex-M7 instructions, "
                 "estimation::WorkCosts; needs --batch-factor-macs > 0); 0: --batch-units units per tick")
      ->transform(int_range(0, 100'000'000));
  app.add_option("--online-trials", sched.online_trials_per_tick,
                 "online mu trials per tick for the three networks together, each at least one (0: no shared bound)")
      ->transform(int_range(0, 100));
  add_target_flags(app, o.topt);
  CliParse p = parse_cli(app, argc, argv);
  if (!p.run) return p;

  o.scenario = to_scenario(flags);
  // The scenario's schedule (--schedule, a scenario file's keys; default: period), then each
  // --batch-* / --online-trials flag given.
  const estimation::BankConfig bank = flight_config(o.scenario).estimators;
  o.sched.batch_units_per_tick = bank.batch_units_per_tick;
  o.sched.batch = bank.batch_schedule;
  o.sched.online_trials_per_tick = bank.online_trials_per_tick;
  const auto given = [&app](const char* flag) { return app.get_option(flag)->count() > 0; };
  if (given("--batch-units")) o.sched.batch_units_per_tick = sched.batch_units_per_tick;
  if (given("--batch-rows")) o.sched.batch.accumulate_rows = sched.batch.accumulate_rows;
  if (given("--batch-trial-rows")) o.sched.batch.trial_rows = sched.batch.trial_rows;
  if (given("--batch-factor-macs")) o.sched.batch.factor_macs = sched.batch.factor_macs;
  if (given("--batch-tick-budget")) o.sched.batch.tick_budget = sched.batch.tick_budget;
  if (given("--online-trials")) o.sched.online_trials_per_tick = sched.online_trials_per_tick;
  const nn::BatchSchedule& b = o.sched.batch;
  if (b.tick_budget > 0 && (b.accumulate_rows == 0 || b.trial_rows == 0 || b.factor_macs == 0)) {
    return cli_error(2, "windhover-wcet: --batch-tick-budget needs --batch-rows, --batch-trial-rows and "
                        "--batch-factor-macs (the units it packs; --schedule coarse has none)");
  }
  o.scenario_path = flags.scenario_file;
  const bool real_sensors = o.scenario.sensors.profile != sitl::SensorProfile::kIdeal;
  if (real_sensors && !given("--episodes")) episodes = "plain";
  o.cycle.clear();
  std::size_t pos = 0;
  while (pos <= episodes.size()) {
    const std::size_t comma = episodes.find(',', pos);
    const std::string item = episodes.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    if (item == "plain") o.cycle.push_back(Episode::kPlain);
    else if ((item == "stuck" || item == "reset") && real_sensors) {
      return cli_error(2, "windhover-wcet: --episodes " + item + ": acts on the snapshot frames, which --sensors " +
                              std::string(sitl::name(o.scenario.sensors.profile)) + " does not send (plain only)");
    } else if (item == "stuck") o.cycle.push_back(Episode::kStuck);
    else if (item == "reset") o.cycle.push_back(Episode::kReset);
    else {
      // A refused value, like every flag's check (docs/cli.md).
      return cli_error(105, "windhover-wcet: --episodes: unknown kind '" + item + "' (plain, stuck, reset)");
    }
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return p;
}

}  // namespace windhover::tools::wcet
