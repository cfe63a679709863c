// windhover-wcet --target cortex-m7: the recorded stream through the Cortex-M7 image in QEMU
// (mps2-an500, -icount shift=7,sleep=off), instructions per tick and per stage counted with
// the board's 25 MHz FPGAIO counter: at shift=7 one instruction advances the virtual clock
// 128 ns = 3.2 counter ticks, so instructions = counter ticks x 5 / 16.
#pragma once

#include "tools/lib/cli/cli_fwd.hpp"

#include <string>

#include "tools/lib/timing/stream.hpp"

namespace windhover::tools::wcet {

struct TargetOptions {
  std::string image;                       ///< the ELF; default: beside windhover-wcet's build tree
  std::string qemu = "qemu-system-arm";
  std::string keep_dir;                    ///< keep the exchange files here (default: a temp dir)
  double cpu_mhz = 480.0;                  ///< clock of the time estimate
  double budget = 0;                       ///< > 0: maximum instructions per tick
  double latency_budget = 0;               ///< > 0: maximum instructions to the rotor command
  double qemu_timeout_s = 600;             ///< QEMU is killed after this long (an image that spins)
};

/// --image --qemu --keep --cpu-mhz --budget (tools/wcet/options.cpp).
void add_target_flags(CLI::App& app, TargetOptions& opt);

/// Runs the stream on the image, prints the report (JSON with json). Exit code for main().
int run_target(const StreamConfig& cfg, const Stream& stream, const TargetOptions& opt, bool json);

}  // namespace windhover::tools::wcet
