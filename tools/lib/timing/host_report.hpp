// The host timing's report (windhover-wcet --target host): the cost table as JSON or as the
// text tables, and the per-tick histogram file (--histogram).
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "tools/lib/timing/host_timing.hpp"
#include "tools/lib/timing/stream.hpp"

namespace windhover::tools::wcet {

/// windhover-wcet --target host --json.
nlohmann::json host_timing_json(const CostTable& table);
/// host_timing_json on one line of out (windhover-wcet --json).
void print_host_timing_json(std::FILE* out, const CostTable& table);
/// windhover-wcet --target cortex-m7 --json: the image's instruction counts (table) as one JSON
/// object on one line of out; all: every tick's total, latency: up to the rotor command;
/// sensors: the stream's sensor profile (ideal, mocap, gnss).
void print_target_json(std::FILE* out, const CostTable& table, const Summary& all, const Summary& latency,
                       std::string_view sensors);

/// The text report: ticks, the real-time set-up lines, the pacer, the tick, latency, stage
/// and phase tables and the histogram.
void print_host_timing(std::FILE* out, const CostTable& table, const Stream& stream, bool cold,
                       const std::vector<std::string>& realtime_lines, const std::string& pacer);

/// tick,us,phase per tick; false when the file cannot be written.
bool write_histogram_csv(const std::string& path, const CostTable& table, const std::vector<std::string>& phases);

}  // namespace windhover::tools::wcet
