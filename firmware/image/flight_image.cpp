// windhover-fw: the flight image for QEMU's mps2 boards. The flight task (the same sources as
// the host's) on a SLCAN port over UART0.
//
// Start-up: the configuration from the semihosting command line (image_config.hpp), one line
// on semihosting. Then the loop, in one of two clockings chosen by the far side:
//   lockstep  every "A" poll ends a burst of received frames: one step() (the control part, then
//             the period's learning with its full counted budget), the frames it sends, then
//             "A\r". The image never reads a clock, so a run is deterministic.
//   timer     after "O" (open, as slcand sends): the SysTick interrupt runs the control part
//             every 10 ms (the command goes out from the handler); the learning runs in thread
//             mode, the main loop, and is pre-empted by the next tick (docs/timing.md,
//             "Pre-emptible learning").
// "C" (close) ends the run: the counters go out on semihosting and the image exits with 0.
//
// Timer mode's priorities and stacks: SysTick and UART0 RX at one priority (board.hpp,
// kSysTickPriority = kUart0RxPriority = 0x80), so the control part and the SLCAN port's
// servicing never pre-empt each other and share the port without a lock; PendSV is not used.
// Both handlers run on the main stack (the linker script's .stack, measured by stack_used);
// the learning runs on its own process stack (g_learning_stack, learning_stack_used), since
// it needs the offline training's ~97 KiB (docs/cortex-m.md) and the handlers ~2 KiB.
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

// Timer mode (the handlers below act only once it is on).
constexpr std::size_t kLearningStackWords = 128u * 1024u / 4u;
alignas(8) std::uint32_t g_learning_stack[kLearningStackWords];
wh::SlcanPort* g_port = nullptr;
wb::TickStampPort* g_stamp = nullptr;
wa::FlightTask* g_task = nullptr;
volatile bool g_timer_mode = false;
struct TimerCounters {
  std::uint64_t ticks = 0;          ///< control parts the SysTick ran
  std::uint64_t late_commands = 0;  ///< ... that ended after the next SysTick had come
  std::uint64_t learning_jobs = 0;  ///< periods the background learning ran
  std::uint32_t control_max_cycles = 0;  ///< the longest, from the tick's start [core cycles]
};
TimerCounters g_timer;

void report(std::string_view key, std::uint64_t value) {
  wb::semihosting::write(" ");
  wb::semihosting::write(key);
  wb::semihosting::write("=");
  wb::semihosting::write_u64(value);
}

}  // namespace

extern "C" void board_uart0_rx_hook() {
  if (g_timer_mode) g_port->service();
}

extern "C" void board_systick_hook() {
  if (!g_timer_mode) return;
  g_port->service();  // whatever arrived since the last UART interrupt
  g_stamp->begin_tick(wb::systick_count());  // this interrupt's RawCommand gets its stamp
  g_task->control_part();
  ++g_timer.ticks;
  // The command is out; the next tick's interrupt already pending means this one overran.
  const std::uint32_t cycles = wb::systick_elapsed_cycles();
  if (wb::systick_pending()) {
    ++g_timer.late_commands;
    g_task->note_deadline_overrun();  // counted by the failsafe, as windhover-fc does
  }
  if (cycles > g_timer.control_max_cycles) g_timer.control_max_cycles = cycles;
}

// Thread mode, process stack: the learning, pre-empted by every tick; asleep when no period
// waits (WFI with interrupts masked: an interrupt between the test and WFI still wakes it).
extern "C" void board_thread_main() {
  while (!g_port->closed()) {
    if (g_task->learning_queued() != 0) {
      if (g_task->learning_part()) ++g_timer.learning_jobs;
      continue;
    }
    wb::interrupts_off();
    if (g_task->learning_queued() == 0 && !g_port->closed()) wb::wait_for_interrupt();
    wb::interrupts_on();
  }
}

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
  wh::SlcanPort& port = *new (g_port_storage) wh::SlcanPort(wb::uart0());
  // The task's port: the SLCAN port, which in timer mode also stamps each tick's RawCommand
  // (tick_stamp_port.hpp; windhover-pil --realtime reads the stamps).
  wb::TickStampPort& stamp_port = *new (g_stamp_storage) wb::TickStampPort(port, wb::uart0());
  wa::FlightTask& task = *new (g_task_storage) wa::FlightTask(g_config, stamp_port);
  g_port = &port;
  g_stamp = &stamp_port;
  g_task = &task;
  wb::semihosting::write("windhover-fw: ready (");
  wb::semihosting::write(sizeof(windhover::Real) == sizeof(double) ? "double" : "float");
  wb::semihosting::write(", estimator ");
  wb::semihosting::write(windhover::estimation::name(g_config.estimator));
  wb::semihosting::write(", trajectory ");
  wb::semihosting::write(windhover::trajectory::name(g_config.trajectory));
  wb::semihosting::write(")\n");

  std::uint64_t steps = 0;
  while (!port.closed()) {
    wb::sleep_until_rx();
    port.service();
    if (port.take_poll()) {
      task.step();
      ++steps;
      port.send_poll_reply();
    } else if (port.opened()) {
      // Timer mode from here to the close: the port belongs to the handlers.
      task.set_background_learning(true);
      wb::set_interrupt_priorities();
      g_timer_mode = true;
      wb::start_systick(g_image.timer_period_us);
      wb::run_on_process_stack(g_learning_stack, kLearningStackWords);
      g_timer_mode = false;  // a SysTick still pending runs no control part
      wb::stop_systick();
      steps += g_timer.ticks;
      break;
    }
  }

  const wa::FlightCounters& c = task.counters();
  const wh::SlcanCounters& s = port.counters();
  std::uint64_t resets = 0;
  // snapshot_counters(): counters() leaves the per-network counters empty (always 0 resets).
  const auto b = task.estimator().bank().snapshot_counters();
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
  report("ticks", g_timer.ticks);
  report("late_commands", g_timer.late_commands);
  report("learning_behind", c.learning_behind);
  report("learning_dropped", c.learning_dropped);
  report("learning_jobs", g_timer.learning_jobs);
  report("control_max_us", g_timer.control_max_cycles / (wb::kCpuClock_Hz / 1'000'000u));
  report("estimator_resets", resets);
  report("slcan_rx_frames", s.rx_frames);
  report("slcan_tx_frames", s.tx_frames);
  report("slcan_rx_malformed", s.rx_malformed);
  report("slcan_rx_overlong", s.rx_overlong);
  report("slcan_rx_overflows", s.rx_overflows);
  report("slcan_rx_unknown", s.rx_unknown);
  report("stack_used", wb::stack_size_bytes() - wb::stack_unused_bytes());
  report("stack_size", wb::stack_size_bytes());
  report("learning_stack_used",
         g_timer.ticks == 0 ? 0
                            : sizeof g_learning_stack -
                                  wb::painted_unused_bytes(g_learning_stack, kLearningStackWords));
  report("learning_stack_size", sizeof g_learning_stack);
  wb::semihosting::write("\n");
  return 0;
}
