// windhover-pil's flights after its checks (tools/pil/main.cpp): the lockstep or real-time PIL
// run, the reference flights it is compared with (--compare-sitl, --compare-lockstep), and what
// it prints: the metrics table or the --json summary, the --ticks-csv rows, the last stderr line.
#include "tools/lib/pil/pil_report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>

#include "hal/slcan/tick_stamp.hpp"
#include "tools/lib/io/output_file.hpp"
#include "tools/lib/io/trace_writer.hpp"
#include "tools/lib/pil/pil_flight.hpp"
#include "tools/lib/runner/summary.hpp"

namespace wt = windhover::tools;

namespace {

// The PIL flight against a reference flight of the same flags (windhover-sim's, or with
// --realtime the lockstep PIL run's): ref_name keys the reference's metrics.
nlohmann::json compare_json(const wt::PilResult& pil, const wt::RunResult& sitl,
                            const std::map<std::uint64_t, std::array<std::int16_t, 4>>& sitl_cmd,
                            const char* ref_name = "sitl") {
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
  j[ref_name] = wt::metrics_json(b);
  j[std::string(ref_name) + "_estimator_resets"] = sitl.estimator_resets;
  j["relative_difference"] = {
      {"mse_x", rel(a.mse_x, b.mse_x)}, {"mse_y", rel(a.mse_y, b.mse_y)}, {"mse_z", rel(a.mse_z, b.mse_z)},
      {"mse_t", rel(a.mse_t, b.mse_t)}, {"max_x", rel(a.max_x, b.max_x)}, {"max_y", rel(a.max_y, b.max_y)},
      {"max_z", rel(a.max_z, b.max_z)}, {"max_t", rel(a.max_t, b.max_t)}};
  return j;
}

nlohmann::json stats_json(const wt::RealtimeSummary::Stats& s) {
  return {{"min", s.min}, {"p50", s.p50}, {"p99", s.p99}, {"p999", s.p999}, {"max", s.max}, {"n", s.n}};
}

nlohmann::json realtime_json(const wt::RealtimePilResult& rt, const wt::RealtimeSummary& s) {
  return {
      {"period_s", rt.period_s},
      {"time_scale", rt.time_scale},
      {"plant_phase", rt.plant_phase},
      {"ticks", s.ticks},
      {"ticks_on_time", s.on_time},
      {"late_commands", s.late_commands},
      {"late_at_plant", s.late_at_plant},
      {"missed_ticks", s.missed},
      {"repeated_ticks", s.repeated},
      {"late_plant_boundaries", s.late_boundaries},
      {"stamps_beyond_last_tick", rt.stamps_beyond},
      {"unknown_lines", rt.unknown_lines},
      {"command_latency_us", stats_json(s.command_latency_us)},
      {"dispatch_us", stats_json(s.dispatch_us)},
      {"interval_jitter_us", stats_json(s.interval_jitter_us)},
      {"boundary_late_us", stats_json(s.boundary_late_us)},
      {"drift_us", s.drift_us},
      {"resolution",
       {{"command_latency_us", 0.04}, {"dispatch_us", 0.04}, {"interval_jitter_us", 1.0}}},
      {"measured",
       "command_latency: the image's SysTick counter (25 MHz, guest clock) from the interrupt to the "
       "RawCommand's last byte written to the UART; dispatch: from the interrupt to the step's start; "
       "interval_jitter: |spacing of the interrupts - Ts| on the host's steady clock, each interrupt "
       "placed at its command's arrival minus the stamped latency (the host's read delay included); "
       "on time: latency below Ts and arrived before the plant's boundary"}};
}

/// The image's counters of the learning that fell behind, whichever of them it reports (null:
/// this image does not report it).
nlohmann::json learning_json(const std::map<std::string, std::uint64_t>& c) {
  nlohmann::json j;
  for (const char* key : {"learning_behind", "learning_dropped", "late_commands"}) {
    const auto it = c.find(key);
    j[key] = it == c.end() ? nlohmann::json(nullptr) : nlohmann::json(it->second);
  }
  return j;
}

bool write_ticks_csv(const std::string& path, const wt::RealtimePilResult& rt, std::string& error) {
  const std::string partial = wt::partial_name(path);
  std::FILE* f = std::fopen(partial.c_str(), "w");
  if (f == nullptr) {
    error = path + ": " + std::strerror(errno);
    return false;
  }
  std::fprintf(f, "tick,stamped,command_latency_us,dispatch_us,arrival_ms,interrupt_ms,at_plant,boundary_late_us\n");
  const double us_per_count = 1e6 / static_cast<double>(windhover::hal::slcan::kTickStampCounts_Hz);
  for (std::size_t i = 0; i < rt.ticks.size(); ++i) {
    const wt::RealtimeTick& t = rt.ticks[i];
    const double lat = static_cast<double>(t.command_counts) * us_per_count;
    if (t.stamped) {
      std::fprintf(f, "%zu,1,%.2f,%.2f,%.3f,%.3f,%d,%.1f\n", i + 1, lat,
                   static_cast<double>(t.dispatch_counts) * us_per_count, t.arrival_s * 1e3,
                   t.arrival_s * 1e3 - lat * 1e-3, t.at_plant ? 1 : 0, t.boundary_late_s * 1e6);
    } else {
      std::fprintf(f, "%zu,0,,,,,0,%.1f\n", i + 1, t.boundary_late_s * 1e6);
    }
  }
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) {
    wt::discard_file(partial, path);
    error = path + ": write failed";
    return false;
  }
  return wt::publish_file(partial, path, error);
}

int realtime_main(const wt::PilRequest& o, wt::TraceWriter* trace) {
  const wt::Scenario& sc = o.scenario;
  const wt::RealtimeOptions& ro = o.realtime;
  const wt::RealtimePilResult rt = wt::run_pil_realtime(sc, o.qemu, ro, trace);
  if (!rt.pil.ok) {
    // The ticks that were flown say why (e.g. a link that fell behind): written all the same.
    if (std::string ignored; !o.ticks_csv_path.empty() && !rt.ticks.empty()) write_ticks_csv(o.ticks_csv_path, rt, ignored);
    std::fprintf(stderr, "windhover-pil: %s\n", rt.pil.error.c_str());
    if (!rt.pil.image_output.empty() && o.verbose) std::fprintf(stderr, "image output:\n%s", rt.pil.image_output.c_str());
    return 1;
  }
  const wt::RealtimeSummary s = wt::summarise(rt);
  nlohmann::json pil_json = {{"mode", "realtime"},
                             {"board", o.qemu.board},
                             {"image", o.qemu.image},
                             {"wall_time_s", rt.pil.wall_time_s},
                             {"icount_shift", o.qemu.icount_shift},
                             {"icount_align", o.qemu.icount_align},
                             {"image_counters", rt.pil.image_counters},
                             {"learning", learning_json(rt.pil.image_counters)},
                             {"realtime", realtime_json(rt, s)}};
  if (o.compare_lockstep) {
    wt::QemuOptions lockstep_qemu = o.qemu;
    lockstep_qemu.icount_sleep = false;
    lockstep_qemu.icount_align = false;
    const wt::PilResult lockstep = wt::run_pil(sc, lockstep_qemu, o.tick_timeout_s);
    if (!lockstep.ok) {
      std::fprintf(stderr, "windhover-pil: the lockstep run (--compare-lockstep): %s\n", lockstep.error.c_str());
      return 1;
    }
    nlohmann::json c = compare_json(rt.pil, lockstep.run, lockstep.commands, "lockstep");
    const double ref = lockstep.run.metrics.mse_t;
    c["mse_t_ratio"] = ref != 0.0 ? nlohmann::json(rt.pil.run.metrics.mse_t / ref) : nlohmann::json(nullptr);
    c["lockstep_wall_time_s"] = lockstep.wall_time_s;
    pil_json["compare_lockstep"] = c;
  }
  if (o.compare) {
    wt::RunResult sitl;
    const auto sitl_cmd = wt::sitl_commands(sc, sitl);
    pil_json["compare_sitl"] = compare_json(rt.pil, sitl, sitl_cmd);
  }
  if (!o.ticks_csv_path.empty()) {
    if (std::string error; !write_ticks_csv(o.ticks_csv_path, rt, error)) {
      std::fprintf(stderr, "windhover-pil: cannot write --ticks-csv %s\n", error.c_str());
      return 2;
    }
  }
  if (o.json) {
    nlohmann::json j = wt::run_json(sc, rt.pil.run);
    j.erase("estimators");  // as in lockstep: the image reports its resets only
    j["pil"] = pil_json;
    std::printf("%s\n", j.dump().c_str());
  } else {
    wt::print_metrics_table(stdout, "windhover-pil --realtime", sc, rt.pil.run.metrics);
    std::printf("  real time: %llu of %llu ticks on time, %llu late commands, %llu late at the plant, "
                "%llu missed; interrupt to the RawCommand's last byte p50 %.1f us, p99 %.1f us, max %.1f us\n",
                static_cast<unsigned long long>(s.on_time), static_cast<unsigned long long>(s.ticks),
                static_cast<unsigned long long>(s.late_commands), static_cast<unsigned long long>(s.late_at_plant),
                static_cast<unsigned long long>(s.missed), s.command_latency_us.p50, s.command_latency_us.p99,
                s.command_latency_us.max);
    std::printf("  image counters:");
    for (const auto& [key, value] : rt.pil.image_counters) {
      std::printf(" %s=%llu", key.c_str(), static_cast<unsigned long long>(value));
    }
    std::printf("\n");
    if (o.compare_lockstep) std::printf("  versus lockstep PIL: %s\n", pil_json["compare_lockstep"].dump().c_str());
    if (o.compare) std::printf("  versus windhover-sim: %s\n", pil_json["compare_sitl"].dump().c_str());
  }
  if (!wt::stdout_ok("windhover-pil")) return 2;
  if (trace != nullptr && !trace->close()) {
    std::fprintf(stderr, "windhover-pil: cannot write --trace %s\n", trace->error().c_str());
    return 2;
  }
  std::fprintf(stderr, "windhover-pil: %.2f s real-time flight in %.2f s wall time (%s, %s)\n", sc.duration_s,
               rt.pil.wall_time_s, o.qemu.board.c_str(), o.qemu.image.c_str());
  return 0;
}

int lockstep_main(const wt::PilRequest& o, wt::TraceWriter* trace) {
  const wt::Scenario& sc = o.scenario;
  const wt::QemuOptions& qemu = o.qemu;
  const bool json = o.json;
  const bool compare = o.compare;
  const wt::PilResult pil = wt::run_pil(sc, qemu, o.tick_timeout_s, trace);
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
  if (trace != nullptr && !trace->close()) {
    std::fprintf(stderr, "windhover-pil: cannot write --trace %s\n", trace->error().c_str());
    return 2;
  }
  // Said last, so that a failed run's stderr is its one error line.
  std::fprintf(stderr, "windhover-pil: %.2f s flight in %.2f s wall time (%s, %s)\n", sc.duration_s,
               pil.wall_time_s, qemu.board.c_str(), qemu.image.c_str());
  return 0;
}

}  // namespace

namespace windhover::tools {

int fly_pil_lockstep(const PilRequest& request, TraceWriter* trace) { return lockstep_main(request, trace); }

int fly_pil_realtime(const PilRequest& request, TraceWriter* trace) { return realtime_main(request, trace); }

}  // namespace windhover::tools
