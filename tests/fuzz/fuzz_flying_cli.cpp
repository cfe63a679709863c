// libFuzzer target: the command-line parser every flying program shares (tools/lib/cli/
// scenario_cli.hpp: --scenario --trajectory --payload --wind --estimator --esc --seed
// --duration --mass-handover --sensors and the --plant-*-scale flags), through CLI11 as the programs
// use it.
//
// The input is the argument list, split at NUL bytes. The harness runs in an empty temporary
// directory holding one valid scenario file, s.toml, and skips arguments naming a path with
// '/', so --scenario reaches only s.toml, missing files and directories. Properties: the only
// exceptions are CLI11's parse errors; an accepted command line gives a scenario with a finite
// duration in the documented range [0.01, 3600] s and finite, positive plant factors.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_check.hpp"
#include "tools/lib/cli/scenario_cli.hpp"

namespace wt = windhover::tools;

namespace {

char g_dir[] = "/tmp/windhover-fuzz-cli-XXXXXX";

void remove_dir() {
  std::remove((std::string(g_dir) + "/s.toml").c_str());
  rmdir(g_dir);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  FUZZ_CHECK(mkdtemp(g_dir) != nullptr);
  FUZZ_CHECK(chdir(g_dir) == 0);
  std::atexit(remove_dir);
  std::ofstream("s.toml") << "windhover_scenario = 1\n"
                             "duration_s = 2.5\n"
                             "seed = 3\n"
                             "estimator = \"dob\"\n"
                             "[trajectory]\nkind = \"circular\"\n";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args = windhover::fuzz::split_args(data, size);
  if (args.size() > 32) return 0;
  for (const std::string& a : args) {
    if (a.find('/') != std::string::npos) return 0;
  }
  CLI::App app{"fuzz"};
  wt::ScenarioFlags flags;
  wt::add_scenario_flags(app, flags);
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
  try {
    app.parse(args);
  } catch (const CLI::ParseError&) {
    return 0;  // what the programs report with app.exit() and a non-zero status
  }
  const wt::Scenario sc = wt::to_scenario(flags);
  FUZZ_CHECK(std::isfinite(sc.duration_s) && sc.duration_s >= 0.01 && sc.duration_s <= 3600.0);
  for (double f : {flags.plant_scale.mass, flags.plant_scale.inertia, flags.plant_scale.thrust,
                   flags.plant_scale.drag, flags.plant_scale.arm}) {
    FUZZ_CHECK(std::isfinite(f) && f > 0.0);
  }
  FUZZ_CHECK(std::isfinite(sc.plant.mass_kg) && sc.plant.mass_kg > 0.0);
  return 0;
}
