// What windhover-pil does once its command line, output paths and image are checked: the
// lockstep or the real-time PIL flight, the reference flights it is compared with, and the
// report (the metrics table or one --json object on stdout, --ticks-csv, the trace published
// after the report, a last line on stderr). nlohmann/json stays inside pil_report.cpp.
#pragma once

#include <string>

#include "tools/lib/pil/qemu_process.hpp"
#include "tools/lib/pil/realtime_flight.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools {

class TraceWriter;

/// The flags a PIL flight and its report follow (tools/pil/options.hpp fills them).
struct PilRequest {
  const Scenario& scenario;
  const QemuOptions& qemu;
  double tick_timeout_s;              ///< lockstep: the wait for the image's answer to one tick
  bool json;                          ///< --json
  bool compare;                       ///< --compare-sitl: also fly windhover-sim's flight
  bool verbose;                       ///< QEMU's output on stderr when the image fails
  bool compare_lockstep;              ///< --realtime --compare-lockstep
  const std::string& ticks_csv_path;  ///< --realtime --ticks-csv FILE (empty: none)
  RealtimeOptions realtime;           ///< --plant-phase, --time-scale
};

/// The lockstep PIL flight and its report; trace (may be null) is closed after the report.
/// Returns the exit status: 0, 1 (the image failed), 2 (an output could not be written).
int fly_pil_lockstep(const PilRequest& request, TraceWriter* trace);

/// The same for --realtime: the image in timer mode, the plant on the wall clock
/// (realtime_flight.hpp), with the lockstep run as reference on --compare-lockstep.
int fly_pil_realtime(const PilRequest& request, TraceWriter* trace);

}  // namespace windhover::tools
