// windhover-pil: a processor-in-the-loop flight. The plant runs here; the flight firmware runs
// as the Cortex-M7 image in QEMU (mps2-an500); they exchange the SITL flight's CAN frames as
// SLCAN lines over the emulated UART, in lockstep. Same scenario flags and --json summary as
// windhover-sim.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "tools/io/output_file.hpp"
#include "tools/cli/scenario_cli.hpp"
#include "tools/io/trace_writer.hpp"
#include "tools/pil/pil_flight.hpp"
#include "tools/runner/summary.hpp"

namespace wt = windhover::tools;

namespace {

nlohmann::json compare_json(const wt::PilResult& pil, const wt::RunResult& sitl,
                            const std::map<std::uint64_t, std::array<std::int16_t, 4>>& sitl_cmd) {
  nlohmann::json j;
  // The first tick whose rotor command differs, and by how many LSB (int14 RawCommand units).
  std::int64_t first = -1;
  int first_lsb = 0;
  int max_lsb = 0;
  std::uint64_t differing = 0;
  for (const auto& [tick, cmd] : sitl_cmd) {
    const auto it = pil.commands.find(tick);
    if (it == pil.commands.end()) {
      if (first < 0) first = static_cast<std::int64_t>(tick);
      ++differing;
      continue;
    }
    int lsb = 0;
    for (std::size_t i = 0; i < 4; ++i) lsb = std::max(lsb, std::abs(cmd[i] - it->second[i]));
    if (lsb != 0) {
      ++differing;
      if (first < 0) {
        first = static_cast<std::int64_t>(tick);
        first_lsb = lsb;
      }
    }
    max_lsb = std::max(max_lsb, lsb);
  }
  j["commands_compared"] = sitl_cmd.size();
  j["commands_missing"] = sitl_cmd.size() > pil.commands.size() ? sitl_cmd.size() - pil.commands.size() : 0;
  j["first_differing_tick"] = first < 0 ? nlohmann::json(nullptr) : nlohmann::json(first);
  j["first_difference_lsb"] = first_lsb;
  j["max_difference_lsb"] = max_lsb;
  j["differing_ticks"] = differing;
  const wt::Metrics& a = pil.run.metrics;
  const wt::Metrics& b = sitl.metrics;
  auto rel = [](double x, double y) { return y != 0.0 ? (x - y) / y : (x == 0.0 ? 0.0 : 1.0); };
  j["sitl"] = wt::metrics_json(b);
  j["sitl_estimator_resets"] = sitl.estimator_resets;
  j["relative_difference"] = {
      {"mse_x", rel(a.mse_x, b.mse_x)}, {"mse_y", rel(a.mse_y, b.mse_y)}, {"mse_z", rel(a.mse_z, b.mse_z)},
      {"mse_t", rel(a.mse_t, b.mse_t)}, {"max_x", rel(a.max_x, b.max_x)}, {"max_y", rel(a.max_y, b.max_y)},
      {"max_z", rel(a.max_z, b.max_z)}, {"max_t", rel(a.max_t, b.max_t)}};
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"windhover-pil: processor-in-the-loop flight (plant here, firmware image in QEMU, "
               "CAN frames as SLCAN over the emulated UART, lockstep)"};
  wt::ScenarioFlags flags;
  wt::add_scenario_flags(app, flags);
  wt::QemuOptions qemu;
  qemu.image = WINDHOVER_DEFAULT_IMAGE;
  std::string trace_path;
  bool json = false;
  bool compare = false;
  double tick_timeout_s = 10.0;
  app.add_option("--image", qemu.image, "the firmware image (cmake --build --preset cortex-m7)")
      ->capture_default_str();
  app.add_option("--qemu", qemu.qemu, "the QEMU system emulator")->capture_default_str();
  app.add_option("--board", qemu.board, "QEMU machine: mps2-an500 (Cortex-M7) or mps2-an386 (Cortex-M4F)")
      ->check(CLI::IsMember({"mps2-an500", "mps2-an386"}))
      ->capture_default_str();
  app.add_option("--icount", qemu.icount_shift,
                 "run QEMU with -icount shift=N,sleep=off (virtual time from instruction counts); "
                 "lockstep needs no clock, so this only changes speed")
      ->check(CLI::Range(0, 10));
  app.add_option("--tick-timeout", tick_timeout_s, "seconds to wait for the image's answer to one tick")
      ->check(wt::finite_range(0.1, 600.0))
      ->capture_default_str();
  app.add_option("--trace", trace_path, "write the bus traffic as a candump log to FILE");
  app.add_flag("--compare-sitl", compare,
               "also fly windhover-sim's flight of the same flags and report the first tick where "
               "a rotor command differs");
  app.add_flag("--json", json, "print one JSON summary object on stdout");
  for (const char* flag : {"--trace", "--image"}) app.get_option(flag)->check(wt::file_name());
  CLI11_PARSE(app, argc, argv);

  const wt::Scenario sc = wt::to_scenario(flags);
  std::unique_ptr<wt::TraceWriter> trace;
  if (!trace_path.empty()) {
    trace = std::make_unique<wt::TraceWriter>(trace_path, "vcan0");
    if (!trace->ok()) {
      std::fprintf(stderr, "windhover-pil: cannot write --trace %s\n", trace->error().c_str());
      return 2;
    }
  }
  const wt::PilResult pil = wt::run_pil(sc, qemu, tick_timeout_s, trace.get());
  if (!pil.ok) {
    std::fprintf(stderr, "windhover-pil: %s\n", pil.error.c_str());
    if (!pil.image_output.empty()) std::fprintf(stderr, "image output:\n%s", pil.image_output.c_str());
    return 1;
  }
  if (trace && !trace->close()) {
    std::fprintf(stderr, "windhover-pil: cannot write --trace %s\n", trace->error().c_str());
    return 2;
  }
  std::fprintf(stderr, "windhover-pil: %.2f s flight in %.2f s wall time (%s, %s)\n", sc.duration_s,
               pil.wall_time_s, qemu.board.c_str(), qemu.image.c_str());

  nlohmann::json pil_json = {{"board", qemu.board},
                             {"image", qemu.image},
                             {"wall_time_s", pil.wall_time_s},
                             {"icount_shift", qemu.icount_shift},
                             {"image_counters", pil.image_counters}};
  if (compare) {
    wt::RunResult sitl;
    const auto sitl_cmd = wt::sitl_commands(sc, sitl);
    pil_json["compare_sitl"] = compare_json(pil, sitl, sitl_cmd);
  }
  if (json) {
    nlohmann::json j = wt::run_json(sc, pil.run);
    // The image reports only the estimators' reset count (pil.image_counters), not the full
    // estimator counters windhover-sim prints: leave them out rather than print zeros.
    j.erase("estimators");
    j["pil"] = pil_json;
    std::printf("%s\n", j.dump().c_str());
  } else {
    wt::print_metrics_table(stdout, "windhover-pil", sc, pil.run.metrics);
    std::printf("  image: stack used %llu of %llu B; ticks %llu; missed snapshots %llu\n",
                static_cast<unsigned long long>(pil.image_counters.at("stack_used")),
                static_cast<unsigned long long>(pil.image_counters.at("stack_size")),
                static_cast<unsigned long long>(pil.image_counters.at("steps")),
                static_cast<unsigned long long>(pil.run.fc.missed_snapshots));
    if (compare) std::printf("  versus windhover-sim: %s\n", pil_json["compare_sitl"].dump().c_str());
  }
  return wt::stdout_ok("windhover-pil") ? 0 : 2;
}
