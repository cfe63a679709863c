// A real-time processor-in-the-loop flight (windhover-pil --realtime): the flight image in
// QEMU in timer mode (after "O" one control step per 10 ms SysTick, firmware/image/
// flight_image.cpp), the plant on the host on the wall clock.
//
// The design, as a real-time HIL rig runs it: the plant does not wait for the firmware. Its
// periods are deadlines on the host's steady clock, locked to the image's SysTick: boundary k
// (k = 1 .. last) lies `plant_phase` of a period after the image's interrupt k, as the host
// sees that interrupt (a command's arrival minus the latency the image stamped on it; the least
// delayed of the last 16 such estimates, so the lock follows a guest clock that drifts from
// the host's, as under -icount). At boundary k the plant takes the latest RawCommand
// that reached it (the ESCs hold the last one, as real ESCs do), integrates [t_{k-1}, t_k] and
// sends the sensor frames of t_k, which the image's interrupt k+1 samples. When every command
// arrives before its boundary the frames and commands are those of the lockstep run (sensors
// of t_{k-1} -> command of interrupt k -> plant period [t_{k-1}, t_k]); a command that does
// not is late at the plant, which then flies that period on the command before.
//
// With time_scale F the SysTick (image key timer_period_us=) and the plant's periods are F x Ts
// of wall clock while the flight computes with Ts: a slowed-down run for a link that cannot
// carry a period's frames within Ts (QEMU's UART on a loaded machine: docs/timing.md).
//
// What is measured, per SysTick tick n = 1 .. last:
//   - the image's stamp (hal/slcan/tick_stamp.hpp): SysTick counts from interrupt n to the
//     moment the RawCommand's last byte had been written to the UART, and to the step's start:
//     the guest's clock, 40 ns per count (without -icount QEMU's guest clock is the host's);
//   - the RawCommand's arrival on the host's steady clock (microsecond resolution, host load
//     included); arrival minus the stamped latency places interrupt n on the host's clock,
//     whose spacing gives the tick's jitter.
#pragma once

#include <cstdint>
#include <vector>

#include "hal/bus_observer.hpp"
#include "tools/lib/pil/pil_flight.hpp"

namespace windhover::tools {

struct RealtimeOptions {
  double plant_phase = 0.5;      ///< plant boundary after the image's interrupt [periods], (0, 1)
  /// The wall clock's period is time_scale x Ts (the image's SysTick and the plant's boundaries;
  /// the flight still computes with Ts): 1 is real time, more a slowed-down run for a link
  /// that cannot carry a period's frames within Ts.
  int time_scale = 1;
  double start_timeout_s = 10.0;  ///< the first command must come within this after "O"
};

/// One SysTick tick n of the image (the command for sample n - 1), as seen from both ends.
struct RealtimeTick {
  bool stamped = false;                ///< a RawCommand and its stamp arrived
  std::uint32_t stamps = 0;            ///< stamps received for this tick (1 unless broken)
  std::uint32_t command_counts = 0;    ///< interrupt -> the command's last UART byte [40 ns]
  std::uint32_t dispatch_counts = 0;   ///< interrupt -> start of the step [40 ns]
  double arrival_s = -1.0;             ///< host clock, from "O" [s]
  bool at_plant = false;               ///< arrived before plant boundary n
  double boundary_s = -1.0;            ///< when the host ran plant boundary n [s from "O"]
  double boundary_late_s = 0.0;        ///< how late the host ran it [s]
};

struct RealtimePilResult {
  PilResult pil;                   ///< metrics, counters, commands (by sample), wall time
  std::vector<RealtimeTick> ticks;  ///< ticks[n - 1] for SysTick tick n = 1 .. last
  double period_s = 0.0;  ///< the wall clock's period: time_scale x Ts
  int time_scale = 1;
  double plant_phase = 0.0;
  double first_interrupt_s = 0.0;  ///< interrupt 1 on the host's clock, least delayed estimate [s from "O"]
  std::uint64_t stamps_beyond = 0;  ///< stamps of ticks after the last one (the image ran on)
  std::uint64_t unknown_lines = 0;  ///< lines from the image that were neither frame nor stamp
};

RealtimePilResult run_pil_realtime(const Scenario& scenario, const QemuOptions& qemu,
                                   const RealtimeOptions& options,
                                   hal::BusObserver* bus_observer = nullptr);

/// The summary of a real-time run (--json "realtime"), every figure from result.ticks.
struct RealtimeSummary {
  std::uint64_t ticks = 0;
  std::uint64_t on_time = 0;          ///< stamped, command before the next interrupt, at the plant in time
  std::uint64_t late_commands = 0;    ///< stamped latency >= one period (after the next interrupt)
  std::uint64_t late_at_plant = 0;    ///< arrived after its plant boundary
  std::uint64_t missed = 0;           ///< no command for the tick at all
  std::uint64_t repeated = 0;         ///< ticks with more than one stamp
  std::uint64_t late_boundaries = 0;  ///< plant boundaries the host ran after the next interrupt
  struct Stats {
    double min = 0, p50 = 0, p99 = 0, p999 = 0, max = 0;
    std::uint64_t n = 0;
  };
  Stats command_latency_us;     ///< the image's stamps
  Stats dispatch_us;            ///< the image's stamps
  Stats interval_jitter_us;     ///< |interrupt n - interrupt n-1 - Ts| on the host's clock
  Stats boundary_late_us;       ///< how late the host ran its boundaries
  double drift_us = 0.0;        ///< last interrupt against interrupt 1 + (n - 1) Ts, host clock
};

RealtimeSummary summarise(const RealtimePilResult& result);

}  // namespace windhover::tools
