// windhover-fw: the flight image for QEMU's mps2 boards. The flight task (the same sources as
// the host's) on a SLCAN port over UART0.
//
// Start-up: the configuration from the semihosting command line (image_config.hpp), one line
// on semihosting. Then the loop, in one of two clockings chosen by the far side:
//   lockstep  every "A" poll ends a burst of received frames: one control step, the frames it
//             sends, then "A\r". The image never reads a clock, so a run is deterministic.
//   timer     after "O" (open, as slcand sends): one control step per 10 ms SysTick.
// "C" (close) ends the run: the counters go out on semihosting and the image exits with 0.
#include <new>

#include "firmware/app/flight_task.hpp"
#include "firmware/image/image_config.hpp"
#include "firmware/image/tick_stamp_port.hpp"
#include "hal/board/mps2/board.hpp"
#include "hal/slcan/slcan_port.hpp"

namespace wb = windhover::board;
namespace wh = windhover::hal;
namespace wa = windhover::app;

namespace {

// Static storage, built once in app_main and never destroyed (no exit-time registration, which
// would reach newlib's atexit). The flight task carries the estimators' workspace (~300 KiB).
alignas(wh::SlcanPort) unsigned char g_port_storage[sizeof(wh::SlcanPort)];
alignas(wb::TickStampPort) unsigned char g_stamp_storage[sizeof(wb::TickStampPort)];
alignas(wa::FlightTask) unsigned char g_task_storage[sizeof(wa::FlightTask)];
wa::FlightConfig g_config;
wb::ImageOptions g_image;

void report(std::string_view key, std::uint64_t value) {
  wb::semihosting::write(" ");
  wb::semihosting::write(key);
  wb::semihosting::write("=");
  wb::semihosting::write_u64(value);
}

}  // namespace

extern "C" int app_main() {
  wb::uart0().init();
  std::string_view bad;
  const wb::ConfigStatus st = wb::apply_command_line(wb::semihosting::command_line(), g_config, g_image, bad);
  if (st != wb::ConfigStatus::kOk) {
    wb::semihosting::write("windhover-fw: ");
    wb::semihosting::write(st == wb::ConfigStatus::kUnknownKey ? "unknown argument '" : "bad value in '");
    wb::semihosting::write(bad);
    wb::semihosting::write("'\n");
    return 2;
  }
  wh::SlcanPort& g_port = *new (g_port_storage) wh::SlcanPort(wb::uart0());
  // The task's port: the SLCAN port, which in timer mode also stamps each tick's RawCommand
  // (tick_stamp_port.hpp; windhover-pil --realtime reads the stamps).
  wb::TickStampPort& stamp_port = *new (g_stamp_storage) wb::TickStampPort(g_port, wb::uart0());
  wa::FlightTask& task = *new (g_task_storage) wa::FlightTask(g_config, stamp_port);
  wb::semihosting::write("windhover-fw: ready (");
  wb::semihosting::write(sizeof(windhover::Real) == sizeof(double) ? "double" : "float");
  wb::semihosting::write(", estimator ");
  wb::semihosting::write(windhover::estimation::name(g_config.estimator));
  wb::semihosting::write(", trajectory ");
  wb::semihosting::write(windhover::trajectory::name(g_config.trajectory));
  wb::semihosting::write(")\n");

  std::uint64_t steps = 0;
  bool timer_started = false;
  std::uint32_t ticks_done = 0;
  while (!g_port.closed()) {
    wb::sleep_until_rx();
    g_port.service();
    if (g_port.take_poll()) {
      task.step();
      ++steps;
      g_port.send_poll_reply();
    } else if (g_port.opened()) {
      if (!timer_started) {
        wb::start_systick(g_image.timer_period_us);
        timer_started = true;
      }
      if (wb::systick_count() != ticks_done) {
        ++ticks_done;
        stamp_port.begin_tick(ticks_done);
        task.step();
        ++steps;
      }
    }
  }

  const wa::FlightCounters& c = task.counters();
  const wh::SlcanCounters& s = g_port.counters();
  std::uint64_t resets = 0;
  const auto& b = task.estimator().bank().counters();
  for (const auto* e : {&b.mass, &b.dist_x, &b.dist_y}) {
    resets += e->resets_non_finite + e->resets_divergence + e->resets_mu_limit;
  }
  wb::semihosting::write("windhover-fw: closed");
  report("steps", steps);
  report("snapshots", c.snapshots);
  report("missed_snapshots", c.missed_snapshots);
  report("rejected_frames", c.rejected_frames);
  report("foreign_frames", c.foreign_frames);
  report("tilt_singular", c.tilt_singular);
  report("roll_guarded", c.roll_guarded);
  report("pitch_guarded", c.pitch_guarded);
  report("saturated_rotors", c.saturated_rotors);
  report("clipped_commands", c.clipped_commands);
  report("send_failures", c.send_failures);
  report("estimator_resets", resets);
  report("slcan_rx_frames", s.rx_frames);
  report("slcan_tx_frames", s.tx_frames);
  report("slcan_rx_malformed", s.rx_malformed);
  report("slcan_rx_overlong", s.rx_overlong);
  report("slcan_rx_overflows", s.rx_overflows);
  report("slcan_rx_unknown", s.rx_unknown);
  report("stack_used", wb::stack_size_bytes() - wb::stack_unused_bytes());
  report("stack_size", wb::stack_size_bytes());
  wb::semihosting::write("\n");
  return 0;
}
