// windhover-pil: a processor-in-the-loop flight. The plant runs here; the flight firmware runs
// as the Cortex-M7 image in QEMU (mps2-an500); they exchange the SITL flight's CAN frames as
// SLCAN lines over the emulated UART, in lockstep (or, with --realtime, on the wall clock). Same
// scenario flags and --json summary as windhover-sim. The flights and the report are
// tools/lib/pil/pil_report.hpp.
#include <cstdio>
#include <memory>
#include <string>

#include "tools/lib/io/input_file.hpp"
#include "tools/lib/io/trace_writer.hpp"
#include "tools/lib/pil/image_path.hpp"
#include "tools/lib/pil/pil_report.hpp"
#include "tools/pil/options.hpp"

namespace wt = windhover::tools;

int main(int argc, char** argv) {
  wt::PilOptions o;
  if (const wt::CliParse p = wt::parse_pil_options(argc, argv, wt::default_image_path("cortex-m7", wt::ImageKind::kFlight), o); !p.run) {
    return wt::finish(p);
  }
  const wt::QemuOptions& qemu = o.qemu;
  // Every output and the image are checked before QEMU starts: one line, exit 2.
  if (std::string error; !wt::check_output_paths({{"--scenario", o.scenario_path}, {"--image", qemu.image}},
                                                  {{"--trace", o.trace_path}, {"--ticks-csv", o.ticks_csv_path}}, error)) {
    std::fprintf(stderr, "windhover-pil: cannot write %s\n", error.c_str());
    return 2;
  }
  if (const std::string why = wt::image_problem(qemu.image, "cortex-m7"); !why.empty()) {
    std::fprintf(stderr, "windhover-pil: --image %s: %s\n", qemu.image.c_str(), why.c_str());
    return 2;
  }
  std::unique_ptr<wt::TraceWriter> trace;
  if (!o.trace_path.empty()) {
    trace = std::make_unique<wt::TraceWriter>(o.trace_path, "vcan0");
    if (!trace->ok()) {
      std::fprintf(stderr, "windhover-pil: cannot write --trace %s\n", trace->error().c_str());
      return 2;
    }
  }
  wt::RealtimeOptions realtime;
  realtime.plant_phase = o.plant_phase;
  realtime.time_scale = o.time_scale;
  const wt::PilRequest request{o.scenario, qemu,      o.tick_timeout_s, o.json, o.compare, o.verbose, o.compare_lockstep,
                               o.ticks_csv_path, realtime};
  return o.realtime ? wt::fly_pil_realtime(request, trace.get()) : wt::fly_pil_lockstep(request, trace.get());
}
