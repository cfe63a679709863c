#include "tools/lib/timing/target.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "firmware/estimation/estimator_slot.hpp"
#include "firmware/image/wcet_exchange.hpp"
#include "tools/lib/pil/image_path.hpp"
#include "tools/lib/timing/host_report.hpp"
#include "tools/lib/timing/host_timing.hpp"
#include "tools/lib/timing/replay.hpp"

namespace windhover::tools::wcet {

namespace wx = windhover::image::wcet;

namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t kCalibrationInstructions = 1600;

std::uint32_t word(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

/// Counter ticks to instructions at -icount shift=7 (3.2 ticks per instruction).
double instructions(std::uint32_t ticks) noexcept { return std::round(static_cast<double>(ticks) * 5.0 / 16.0); }

int run_qemu(const TargetOptions& opt, const std::string& image, const fs::path& dir, std::string& log) {
  const fs::path log_path = dir / "qemu.log";
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(126);
    std::FILE* lf = std::freopen(log_path.c_str(), "w", stderr);
    if (lf == nullptr) _exit(126);
    if (std::freopen("/dev/null", "w", stdout) == nullptr) _exit(126);
    const std::string sh = "enable=on,target=native,arg=stream.bin records.bin";
    execlp(opt.qemu.c_str(), opt.qemu.c_str(), "-M", "mps2-an500", "-nographic", "-monitor", "none",
           "-serial", "none", "-icount", "shift=7,sleep=off", "-semihosting-config", sh.c_str(), "-kernel",
           image.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  // An image that never exits (a wrong ELF spinning in a fault handler) is killed, not waited for.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(opt.qemu_timeout_s);
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w < 0) return -1;
    if (w == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      log = "QEMU killed after --qemu-timeout " + std::to_string(static_cast<long long>(opt.qemu_timeout_s)) +
            " s (the image did not exit)\n";
      return -2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::ifstream in(log_path);
  log.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

int run_target(const StreamConfig& cfg, const Stream& stream, const TargetOptions& opt, bool json) {
  (void)cfg;
  // Absolute: QEMU runs in the exchange directory.
  const std::string image =
      opt.image.empty() ? default_image_path("cortex-m7", ImageKind::kTiming) : fs::absolute(opt.image).string();
  if (const std::string why = image.empty() ? std::string() : image_problem(image, "cortex-m7");
      !image.empty() && fs::exists(image) && !why.empty()) {
    std::fprintf(stderr, "windhover-wcet: --image %s: %s\n", image.c_str(), why.c_str());
    return 2;
  }
  if (image.empty() || !fs::exists(image)) {
    std::fprintf(stderr,
                 "windhover-wcet: no Cortex-M7 image at '%s' (build it: cmake --preset cortex-m7 && "
                 "cmake --build --preset cortex-m7 --target windhover-wcet-image, or pass --image)\n",
                 image.c_str());
    return 2;
  }
  fs::path dir;
  std::error_code ec;
  if (!opt.keep_dir.empty()) {
    dir = opt.keep_dir;
    fs::create_directories(dir, ec);
  } else {
    char tmpl[] = "/tmp/windhover-wcet-XXXXXX";
    if (mkdtemp(tmpl) == nullptr) {
      std::fprintf(stderr, "windhover-wcet: cannot make a temporary directory\n");
      return 2;
    }
    dir = tmpl;
  }
  std::string error;
  if (!write_stream_file(stream, (dir / "stream.bin").string(), error)) {
    std::fprintf(stderr, "windhover-wcet: %s\n", error.c_str());
    return 2;
  }
  std::string log;
  const int rc = run_qemu(opt, image, dir, log);
  if (rc == -2) {
    if (opt.keep_dir.empty()) fs::remove_all(dir, ec);
    std::fprintf(stderr, "windhover-wcet: %s", log.c_str());
    return 1;
  }
  std::vector<std::uint8_t> rec;
  {
    std::ifstream in(dir / "records.bin", std::ios::binary);
    rec.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (opt.keep_dir.empty()) fs::remove_all(dir, ec);
  if (rc != 0) {
    // One line: QEMU's first line says why; the whole log (registers and all) stays in --keep DIR.
    const std::string first = log.substr(0, log.find('\n'));
    std::fprintf(stderr, "windhover-wcet: the image in QEMU exited with %d%s%s%s\n", rc, first.empty() ? "" : ": ",
                 first.substr(0, 200).c_str(), opt.keep_dir.empty() ? " (--keep DIR keeps QEMU's log)" : "");
    return 1;
  }
  if (rec.size() < wx::kRecordHeaderBytes || word(rec.data()) != wx::kRecordMagic ||
      word(rec.data() + 4) != wx::kRecordVersion || word(rec.data() + 8) != stream.ticks.size() ||
      rec.size() != wx::kRecordHeaderBytes + wx::kRecordBytes * stream.ticks.size()) {
    std::fprintf(stderr, "windhover-wcet: the image's record file is malformed (%zu bytes)\n", rec.size());
    return 1;
  }
  const std::uint32_t cal_ticks = word(rec.data() + 12);
  if (instructions(cal_ticks) != kCalibrationInstructions) {
    std::fprintf(stderr,
                 "windhover-wcet: calibration failed: %u counter ticks for %u instructions (x 5/16 = %.0f): "
                 "not -icount shift=7?\n",
                 cal_ticks, kCalibrationInstructions, instructions(cal_ticks));
    return 1;
  }
  const double probe_instr = instructions(word(rec.data() + 16));

  CostTable table;
  std::uint64_t digest_equal = 0;
  for (std::size_t k = 0; k < stream.ticks.size(); ++k) {
    const std::uint8_t* r = rec.data() + wx::kRecordHeaderBytes + wx::kRecordBytes * k;
    std::array<double, hal::kStageCount> st{};
    std::array<std::uint8_t, hal::kStageCount> entries{};
    for (std::size_t i = 0; i < hal::kStageCount; ++i) {
      st[i] = instructions(word(r + offsetof(wx::TickRecord, stage) + 4 * i));
      entries[i] = r[offsetof(wx::TickRecord, entries) + i];
    }
    TickPhase ph;
    for (std::size_t i = 0; i < 3; ++i) {
      ph.before[i] = r[offsetof(wx::TickRecord, before) + i];
      ph.after[i] = r[offsetof(wx::TickRecord, after) + i];
      ph.trials[i] = r[offsetof(wx::TickRecord, trials) + i];
      ph.reset[i] = r[offsetof(wx::TickRecord, reset) + i] != 0;
      constexpr auto kBatch = static_cast<std::uint8_t>(estimation::EstimatorPhase::kBatch);
      if (ph.before[i] == kBatch || ph.after[i] == kBatch) ph.batch_owner = static_cast<int>(i);
    }
    ph.snapshot = r[offsetof(wx::TickRecord, snapshot)] != 0;
    ph.neuro = r[offsetof(wx::TickRecord, neuro)] != 0;
    ph.estimator = stream.estimator;
    ph.units = {entries[static_cast<std::size_t>(hal::Stage::kTrainAccumulate)],
                entries[static_cast<std::size_t>(hal::Stage::kTrainSolve)],
                entries[static_cast<std::size_t>(hal::Stage::kTrainTrial)]};
    if (word(r + offsetof(wx::TickRecord, digest)) == stream.command_digest[k]) ++digest_equal;
    table.add(k, ph, instructions(word(r + offsetof(wx::TickRecord, total))), st, entries);
  }

  const Summary all = summarize(table.tick);
  const double mhz = opt.cpu_mhz;
  const double est1 = all.max / mhz;        // 1 cycle per instruction [us]
  const double est2 = 2.0 * all.max / mhz;  // 2 cycles per instruction
  int exit_code = 0;
  if (opt.budget > 0) {
    for (std::size_t c = 0; c < kPhaseCategoryCount; ++c) {
      const double worst = table.worst_in_phase_cost[c];
      if (worst > opt.budget) {
        std::fprintf(stderr, "windhover-wcet: over budget: phase %s, tick %llu: %.0f instructions > %.0f\n",
                     std::string(name(static_cast<PhaseCategory>(c))).c_str(),
                     static_cast<unsigned long long>(table.worst_in_phase[c]), worst, opt.budget);
        exit_code = 1;
      }
    }
  }
  const Summary lat = summarize(table.latency);
  if (opt.latency_budget > 0 && lat.max > opt.latency_budget) {
    std::fprintf(stderr, "windhover-wcet: over the latency budget: tick %llu: %.0f instructions to its command > %.0f\n",
                 static_cast<unsigned long long>(table.worst_latency_tick), lat.max, opt.latency_budget);
    exit_code = 1;
  }
  if (json) {
    print_target_json(stdout, table, all, lat, sitl::name(stream.sensors));
    return exit_code;
  }
  std::printf("windhover-wcet --target cortex-m7: %llu ticks of %zu episodes (sensors %s) through %s in QEMU "
              "(mps2-an500, -icount shift=7,sleep=off)\n",
              static_cast<unsigned long long>(all.n), stream.episodes.size(),
              std::string(sitl::name(stream.sensors)).c_str(), image.c_str());
  std::printf("counter check: %u FPGAIO ticks for %u instructions (x 5/16 exact); the probe costs %.0f "
              "instructions per tick with every stage entered\n",
              cal_ticks, kCalibrationInstructions, probe_instr);
  std::printf("rotor commands equal to the host recording's: %llu of %zu ticks\n",
              static_cast<unsigned long long>(digest_equal), stream.ticks.size());
  std::printf("instructions per tick: min %.0f  median %.0f  p99 %.0f  max %.0f\n", all.min, all.median, all.p99,
              all.max);
  std::printf("worst tick %llu: %s\n", static_cast<unsigned long long>(table.worst_tick), table.worst_phase.c_str());
  std::printf("command latency (the tick up to the rotor command and NodeStatus; learning runs after it): "
              "median %.0f  p99 %.0f  max %.0f instructions (tick %llu)\n",
              lat.median, lat.p99, lat.max, static_cast<unsigned long long>(table.worst_latency_tick));
  std::printf("ESTIMATE of the worst tick at %.0f MHz (QEMU counts instructions, not cycles): %.1f us at 1 "
              "cycle per instruction, %.1f us at 2\n",
              mhz, est1, est2);
  std::printf("\n%-18s %8s %12s %12s %12s %12s\n", "stage [instr]", "ticks", "median", "p99", "max", "worst tick");
  for (std::size_t i = 0; i < hal::kStageCount; ++i) {
    const Summary s = summarize(table.stage[i]);
    std::printf("%-18s %8llu %12.0f %12.0f %12.0f %12.0f\n", std::string(hal::kStageNames[i]).c_str(),
                static_cast<unsigned long long>(s.n), s.median, s.p99, s.max, table.worst_stages[i]);
  }
  std::printf("\n%-28s %8s %12s %12s %10s\n", "phase [instr]", "ticks", "median", "max", "worst at");
  for (std::size_t c = 0; c < kPhaseCategoryCount; ++c) {
    const Summary s = summarize(table.by_phase[c]);
    std::printf("%-28s %8llu %12.0f %12.0f %10llu\n", std::string(name(static_cast<PhaseCategory>(c))).c_str(),
                static_cast<unsigned long long>(s.n), s.median, s.max,
                static_cast<unsigned long long>(table.worst_in_phase[c]));
  }
  return exit_code;
}

}  // namespace windhover::tools::wcet
