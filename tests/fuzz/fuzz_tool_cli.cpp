// libFuzzer target: the command-line parser of every program (tools/*/options.cpp:
// parse_sim_options, parse_pil_options, ... parse_faultproxy_options), each a function that
// fills an options struct and returns a CliParse, as main() calls it.
//
// One target for all programs (docs/fuzzing.md): the first input byte, modulo 12, chooses the
// program (0 sim, 1 pil, 2 fc, 3 plant, 4 campaign, 5 faults, 6 train, 7 replay, 8 wcet,
// 9 qformat, 10 canbench, 11 faultproxy); the rest is the argument list, split at NUL bytes, after the
// program name. The harness runs in an empty temporary directory holding one valid scenario
// file, s.toml, and a directory d, and skips arguments naming a path with '/', so file flags
// reach only s.toml, d, and missing files.
//
// Properties: no exception leaves a parser (no exit, no abort); a refused command line has a
// non-zero exit status below 128 and an error on one line (plus CLI11's "Run with --help" hint;
// not counted when an argument holds a newline, which the error may quote), nothing on stdout; --help is exit
// 0 with the help on stdout and nothing on stderr; an accepted command line holds only values
// in the documented ranges (finite durations, seeds, counts), per program below.
#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_check.hpp"
#include "tools/campaign/options.hpp"
#include "tools/lib/campaign/campaign_run.hpp"
#include "tools/faultproxy/options.hpp"
#include "tools/faults/options.hpp"
#include "tools/pil/options.hpp"
#include "tools/qformat/options.hpp"
#include "tools/replay/options.hpp"
#include "tools/sim/options.hpp"
#include "tools/train/options.hpp"
#include "tools/wcet/options.hpp"
#if WINDHOVER_FUZZ_SOCKETCAN
#include "tools/bench/options.hpp"
#include "tools/fc/options.hpp"
#include "tools/plant/options.hpp"
#endif

namespace wt = windhover::tools;

namespace {

char g_dir[] = "/tmp/windhover-fuzz-tool-cli-XXXXXX";
bool g_print = false;  // FUZZ_TOOL_CLI_PRINT=1: print each parse's outcome (replaying an input)

void remove_dir() {
  std::remove((std::string(g_dir) + "/s.toml").c_str());
  rmdir((std::string(g_dir) + "/d").c_str());
  rmdir(g_dir);
}

void check_scenario(const wt::Scenario& sc) {
  FUZZ_CHECK(std::isfinite(sc.duration_s) && sc.duration_s >= 0.01 && sc.duration_s <= 3600.0);
  FUZZ_CHECK(std::isfinite(sc.plant.mass_kg) && sc.plant.mass_kg > 0.0);
}

bool finite_in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

using Argv = std::vector<const char*>;

// One program: parses argv and checks what an accepted command line holds.
wt::CliParse sim(const Argv& a) {
  wt::SimOptions o;
  wt::CliParse p = wt::parse_sim_options(static_cast<int>(a.size()), a.data(), o);
  if (p.run) check_scenario(o.scenario);
  return p;
}

wt::CliParse pil(const Argv& a) {
  wt::PilOptions o;
  wt::CliParse p = wt::parse_pil_options(static_cast<int>(a.size()), a.data(), "image.elf", o);
  if (p.run) {
    check_scenario(o.scenario);
    FUZZ_CHECK(finite_in(o.tick_timeout_s, 0.1, 600.0));
    FUZZ_CHECK(o.qemu.icount_shift >= -1 && o.qemu.icount_shift <= 10);
    FUZZ_CHECK(!o.qemu.image.empty());
  }
  return p;
}

wt::CliParse campaign(const Argv& a) {
  wt::CampaignOptions o;
  wt::CliParse p = wt::parse_campaign_options(static_cast<int>(a.size()), a.data(), o);
  if (p.run) {
    FUZZ_CHECK(o.seeds >= 1 && o.seeds <= 100000);
    FUZZ_CHECK(o.jobs >= 1 && o.jobs <= 1024);
    FUZZ_CHECK(!o.given_duration || finite_in(o.duration_s, 0.01, 3600.0));
    FUZZ_CHECK(o.shard_text.empty() || wt::parse_shard(o.shard_text));
    FUZZ_CHECK(o.files.empty() || (!o.given_experiments && !o.given_payload_or_wind));
    FUZZ_CHECK(!(o.given_experiments && o.given_payload_or_wind));
    for (double f : {o.plant_scale.mass, o.plant_scale.inertia, o.plant_scale.thrust, o.plant_scale.drag,
                     o.plant_scale.arm}) {
      FUZZ_CHECK(finite_in(f, 0.05, 20.0));
    }
  }
  return p;
}

wt::CliParse faults(const Argv& a) {
  wt::FaultsOptions o;
  wt::CliParse p = wt::parse_faults_options(static_cast<int>(a.size()), a.data(), o);
  if (p.run) {
    FUZZ_CHECK(o.seeds >= 1 && o.seeds <= 1000);
    FUZZ_CHECK(finite_in(o.duration_s, 0.01, 3600.0));
  }
  return p;
}

wt::CliParse train(const Argv& a) {
  wt::TrainOptions o;
  wt::CliParse p = wt::parse_train_options(static_cast<int>(a.size()), a.data(), o);
  if (p.run) {
    FUZZ_CHECK(!o.csv_paths.empty() && !o.out_path.empty());
    FUZZ_CHECK(o.epochs >= 1 && o.epochs <= 100000);
    FUZZ_CHECK(o.seed <= UINT64_MAX - 2);
    FUZZ_CHECK(finite_in(o.from_s, 0.0, 1e9) && finite_in(o.to_s, 0.0, 1e9));
    FUZZ_CHECK(!o.given_to || o.to_s > o.from_s);
  }
  return p;
}

wt::CliParse replay(const Argv& a) {
  wt::ReplayToolOptions o;
  wt::CliParse p = wt::parse_replay_options(static_cast<int>(a.size()), a.data(), o);
  if (p.run) {
    FUZZ_CHECK(finite_in(o.replay.from_s, 0.0, 1e9));
    FUZZ_CHECK(finite_in(o.replay.to_s, 0.0, 1e9) || o.replay.to_s == HUGE_VAL);
    FUZZ_CHECK(finite_in(o.replay.tolerance_radps, 0.0, 1e6));
    FUZZ_CHECK(o.flags.options.empty());  // no pointer into the parser's CLI::App is kept
    FUZZ_CHECK(!o.is_given("--scenario"));
    FUZZ_CHECK(o.target == "host" || (o.weights_path.empty() && o.plant_side_path.empty() && !o.parse_only));
  }
  return p;
}

wt::CliParse wcet(const Argv& a) {
  windhover::tools::wcet::WcetOptions o;
  wt::CliParse p = windhover::tools::wcet::parse_wcet_options(static_cast<int>(a.size()), a.data(), o);
  if (p.run) {
    check_scenario(o.scenario);
    FUZZ_CHECK(!o.cycle.empty());
    // A sensor profile's stream has plain episodes only (stream.hpp).
    for (const windhover::tools::wcet::Episode e : o.cycle) {
      FUZZ_CHECK(o.scenario.sensors.profile == windhover::sitl::SensorProfile::kIdeal ||
                 e == windhover::tools::wcet::Episode::kPlain);
    }
    FUZZ_CHECK(o.ticks <= 10'000'000);
    FUZZ_CHECK(o.rt_priority >= 0 && o.rt_priority <= 99);
  }
  return p;
}

wt::CliParse qformat(const Argv& a) {
  wt::QformatOptions o;
  wt::CliParse p = wt::parse_qformat_options(static_cast<int>(a.size()), a.data(), o);
  if (p.run) FUZZ_CHECK(o.check_path.empty() || o.update_path.empty());
  return p;
}

wt::CliParse faultproxy(const Argv& a) {
  wt::FaultProxyOptions o;
  wt::CliParse p = wt::parse_faultproxy_options(static_cast<int>(a.size()), a.data(), o);
  if (p.run) {
    FUZZ_CHECK(!o.fc_iface.empty() && !o.plant_iface.empty() && o.fc_iface != o.plant_iface);
    FUZZ_CHECK(o.mode == "lockstep" || o.mode == "realtime");
    FUZZ_CHECK(finite_in(o.relay.start_timeout_s, 0.0, 86400.0));
    FUZZ_CHECK(finite_in(o.relay.idle_exit_s, 0.0, 86400.0));
    for (const auto& f : o.faults) {
      FUZZ_CHECK(f.start_s >= 0.0 && f.end_s > f.start_s);
      FUZZ_CHECK(f.probability >= 0.0 && f.probability <= 1.0);
    }
  }
  return p;
}

#if WINDHOVER_FUZZ_SOCKETCAN
wt::CliParse fc(const Argv& a) {
  wt::FcOptions o;
  wt::CliParse p = wt::parse_fc_options(static_cast<int>(a.size()), a.data(), o);
  if (p.run) {
    check_scenario(o.scenario);
    FUZZ_CHECK(finite_in(o.drive.start_timeout_s, 0.0, 86400.0));
    FUZZ_CHECK(finite_in(o.drive.idle_exit_s, 0.0, 86400.0));
    FUZZ_CHECK(finite_in(o.drive.truth_grace_ms, 0.0, 10000.0));
    FUZZ_CHECK(o.drive.phase_us <= 9000 && o.drive.late_us >= 1 && o.drive.late_us <= 1000000);
    FUZZ_CHECK(o.proc.mode == "lockstep" || o.proc.mode == "realtime");
  }
  return p;
}

wt::CliParse plant(const Argv& a) {
  wt::PlantOptions o;
  wt::CliParse p = wt::parse_plant_options(static_cast<int>(a.size()), a.data(), o);
  if (p.run) {
    check_scenario(o.scenario);
    FUZZ_CHECK(finite_in(o.drive.start_timeout_s, 0.01, 86400.0));
    FUZZ_CHECK(finite_in(o.drive.step_timeout_ms, 1.0, 600000.0));
    FUZZ_CHECK(finite_in(o.linger_ms, 0.0, 2000.0));
    FUZZ_CHECK(o.drive.window_us >= 100 && o.drive.window_us <= 9900);
    FUZZ_CHECK(o.proc.mode == "lockstep" || o.proc.mode == "realtime");
  }
  return p;
}

wt::CliParse canbench(const Argv& a) {
  wt::CanbenchOptions o;
  wt::CliParse p = wt::parse_canbench_options(static_cast<int>(a.size()), a.data(), o);
  if (p.run) {
    FUZZ_CHECK(o.rounds >= 1 && o.rounds <= 100'000'000);
    FUZZ_CHECK(o.frames >= 1 && o.frames <= 1'000'000'000);
    FUZZ_CHECK(o.warmup <= 100'000'000);
  }
  return p;
}
#endif

struct Program {
  const char* name;
  wt::CliParse (*parse)(const Argv&);
};

// Fixed order, whatever is built, so that a seed means the same program in every build.
constexpr Program kPrograms[] = {
    {"windhover-sim", &sim},
    {"windhover-pil", &pil},
#if WINDHOVER_FUZZ_SOCKETCAN
    {"windhover-fc", &fc},
    {"windhover-plant", &plant},
#else
    {"windhover-fc", nullptr},
    {"windhover-plant", nullptr},
#endif
    {"windhover-campaign", &campaign},
    {"windhover-faults", &faults},
    {"windhover-train", &train},
    {"windhover-replay", &replay},
    {"windhover-wcet", &wcet},
    {"windhover-qformat", &qformat},
#if WINDHOVER_FUZZ_SOCKETCAN
    {"windhover-canbench", &canbench},
#else
    {"windhover-canbench", nullptr},
#endif
    {"windhover-faultproxy", &faultproxy},
};
constexpr std::size_t kProgramCount = sizeof kPrograms / sizeof kPrograms[0];
static_assert(kProgramCount == 12);

constexpr const char* kHint = "Run with --help for more information.";

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  g_print = std::getenv("FUZZ_TOOL_CLI_PRINT") != nullptr;
  FUZZ_CHECK(mkdtemp(g_dir) != nullptr);
  FUZZ_CHECK(chdir(g_dir) == 0);
  FUZZ_CHECK(mkdir("d", 0700) == 0);
  std::atexit(remove_dir);
  std::ofstream("s.toml") << "windhover_scenario = 1\n"
                             "duration_s = 2.5\n"
                             "seed = 3\n"
                             "estimator = \"dob\"\n"
                             "[trajectory]\nkind = \"circular\"\n";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const Program& prog = kPrograms[data[0] % kProgramCount];
  if (prog.parse == nullptr) return 0;
  const std::vector<std::string> args = windhover::fuzz::split_args(data + 1, size - 1);
  if (args.size() > 32) return 0;
  std::size_t newlines = 0;
  for (const std::string& a : args) {
    if (a.find('/') != std::string::npos) return 0;
    newlines += static_cast<std::size_t>(std::count(a.begin(), a.end(), '\n'));
  }
  Argv argv{prog.name};
  for (const std::string& a : args) argv.push_back(a.c_str());

  wt::CliParse p;
  try {
    p = prog.parse(argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: exception from the parser: %s\n", prog.name, e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "%s: exception from the parser\n", prog.name);
    std::abort();
  }
  if (g_print) {
    std::fprintf(stderr, "%s: run %d, exit %d, stdout %zu bytes, stderr:\n%s\n", prog.name, p.run ? 1 : 0,
                 p.exit_code, p.out.size(), p.err.c_str());
  }
  if (p.run) {
    FUZZ_CHECK(p.exit_code == 0 && p.out.empty() && p.err.empty());
    return 0;
  }
  if (p.exit_code == 0) {  // --help
    FUZZ_CHECK(!p.out.empty() && p.err.empty());
    return 0;
  }
  FUZZ_CHECK(p.exit_code > 0 && p.exit_code < 128);
  FUZZ_CHECK(p.out.empty());
  FUZZ_CHECK(!p.err.empty() && p.err.back() == '\n');
  // One line naming what was wrong, CLI11's hint aside (an argument holding a newline, which
  // the message may quote, can add lines: not counted then).
  if (newlines != 0) return 0;
  std::size_t lines = 0;
  std::size_t from = 0;
  while (from < p.err.size()) {
    const std::size_t nl = p.err.find('\n', from);
    const std::string line = p.err.substr(from, nl - from);
    if (line != kHint) ++lines;
    from = nl + 1;
  }
  FUZZ_CHECK(lines == 1);
  return 0;
}
