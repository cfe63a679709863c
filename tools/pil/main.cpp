// windhover-pil: a processor-in-the-loop flight. The plant runs here; the flight firmware runs
// as the Cortex-M7 image in QEMU (mps2-an500); they exchange the SITL flight's CAN frames as
// SLCAN lines over the emulated UART, in lockstep. Same scenario flags and --json summary as
// windhover-sim.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "tools/lib/io/input_file.hpp"
#include "tools/lib/io/output_file.hpp"
#include "tools/pil/options.hpp"
#include "tools/lib/io/trace_writer.hpp"
#include "tools/lib/pil/image_path.hpp"
#include "tools/lib/pil/pil_flight.hpp"
#include "tools/lib/runner/summary.hpp"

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
  wt::PilOptions o;
  if (const wt::CliParse p = wt::parse_pil_options(argc, argv, wt::default_image_path("cortex-m7", wt::ImageKind::kFlight), o); !p.run) {
    return wt::finish(p);
  }
  const wt::Scenario& sc = o.scenario;
  const wt::QemuOptions& qemu = o.qemu;
  const std::string& trace_path = o.trace_path;
  const bool json = o.json;
  const bool compare = o.compare;
  const double tick_timeout_s = o.tick_timeout_s;
  // Every output and the image are checked before QEMU starts: one line, exit 2.
  if (std::string error; !wt::check_output_paths({{"--scenario", o.scenario_path}, {"--image", qemu.image}},
                                                  {{"--trace", trace_path}}, error)) {
    std::fprintf(stderr, "windhover-pil: cannot write %s\n", error.c_str());
    return 2;
  }
  if (const std::string why = wt::image_problem(qemu.image, "cortex-m7"); !why.empty()) {
    std::fprintf(stderr, "windhover-pil: --image %s: %s\n", qemu.image.c_str(), why.c_str());
    return 2;
  }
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
    if (!pil.image_output.empty() && o.verbose) std::fprintf(stderr, "image output:\n%s", pil.image_output.c_str());
    return 1;
  }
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
  // The trace is published only after the report reached standard output.
  if (!wt::stdout_ok("windhover-pil")) return 2;
  if (trace && !trace->close()) {
    std::fprintf(stderr, "windhover-pil: cannot write --trace %s\n", trace->error().c_str());
    return 2;
  }
  // Said last, so that a failed run's stderr is its one error line.
  std::fprintf(stderr, "windhover-pil: %.2f s flight in %.2f s wall time (%s, %s)\n", sc.duration_s,
               pil.wall_time_s, qemu.board.c_str(), qemu.image.c_str());
  return 0;
}
