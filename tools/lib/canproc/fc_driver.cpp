#include "tools/lib/canproc/fc_driver.hpp"

#include <cmath>

#include "firmware/control/period.hpp"
#include "tools/lib/canproc/tick_done.hpp"

namespace windhover::tools {
namespace {
std::int64_t to_us(double s) { return static_cast<std::int64_t>(std::llround(s * 1e6)); }
}  // namespace

const char* to_string(FcExit e) noexcept {
  switch (e) {
    case FcExit::kIdle: return "idle";
    case FcExit::kSignal: return "signal";
    case FcExit::kNoPlant: return "start_timeout";
    case FcExit::kPortError: return "port_error";
  }
  return "?";
}

void FcDriver::on_frame(const hal::ReceivedFrame& rf) noexcept {
  w_.last_frame_us = rf.timestamp_us;
  if (rf.frame.error && errors_ != nullptr) errors_->on_error_frame(rf.frame);
  const std::uint32_t before = w_.sensors.counters().snapshots;
  if (w_.sensors.on_frame(rf) == can::RxStatus::kUnknownId) w_.truth.on_frame(rf);
  if (w_.sensors.counters().snapshots != before) w_.sensor_complete_us = rf.timestamp_us;
}

void FcDriver::pump() noexcept {
  q_.pump([this](const hal::ReceivedFrame& rf) { on_frame(rf); });
}

// Waits for frames until `ready()` holds. false with why set on timeout, signal or error.
// one_set (lockstep): take frames only up to the one that completes the set, so a later tick's
// frames wait in the port (a fast sender, e.g. canplayer, may have queued several). Realtime
// takes all: its first deadline is fixed from the latest snapshot's arrival, not from a stale
// one re-published while the fc was starting.
template <typename Ready>
bool FcDriver::pump_until(std::int64_t timeout_us, Ready ready, FcExit& why, bool one_set) {
  const std::uint64_t start = env_.now_us();
  for (;;) {
    if (one_set) {
      q_.pump_through([&](const hal::ReceivedFrame& rf) {
        on_frame(rf);
        return ready();
      });
    } else {
      pump();
    }
    if (ready()) return true;
    if (env_.stop_requested()) {
      why = FcExit::kSignal;
      return false;
    }
    std::int64_t left = -1;
    if (timeout_us >= 0) {
      left = timeout_us - static_cast<std::int64_t>(env_.now_us() - start);
      if (left <= 0) {
        why = FcExit::kIdle;
        return false;
      }
    }
    if (!env_.wait_readable(left)) {
      why = FcExit::kPortError;
      return false;
    }
  }
}

FcExit FcDriver::run_lockstep_real_sensors(const FcDriverSettings& s, app::FlightTask& fc,
                                           FcLockstepResult& res) {
  const std::int64_t start_us = s.start_timeout_s > 0 ? to_us(s.start_timeout_s) : -1;
  const std::int64_t idle_us = s.idle_exit_s > 0 ? to_us(s.idle_exit_s) : -1;
  for (;;) {
    FcExit why = FcExit::kIdle;
    const std::int64_t wait_us = res.steps == 0 ? start_us : idle_us;
    if (!pump_until(wait_us, [&] { return w_.truth_ready(); }, why, /*one_set=*/true)) {
      if (why == FcExit::kIdle && res.steps == 0) return FcExit::kNoPlant;
      return why;
    }
    w_.consume();
    if (listener_ != nullptr) listener_->before_step(res.steps);
    fc.step();
    ++res.steps;
    // The tick's answer, after whatever the step sent (its command, if any).
    if (q_.send(tick_done_frame()) != hal::SendStatus::kOk) ++res.tick_done_failures;
  }
}

FcExit FcDriver::run_lockstep(const FcDriverSettings& s, app::FlightTask& fc, FcLockstepResult& res) {
  if (s.real_sensors) return run_lockstep_real_sensors(s, fc, res);
  const std::int64_t grace_us = to_us(s.truth_grace_ms / 1000.0);
  const std::int64_t start_us = s.start_timeout_s > 0 ? to_us(s.start_timeout_s) : -1;
  const std::int64_t idle_us = s.idle_exit_s > 0 ? to_us(s.idle_exit_s) : -1;
  bool truth_seen = false;
  for (;;) {
    FcExit why = FcExit::kIdle;
    const std::int64_t wait_us = res.steps == 0 ? start_us : idle_us;
    if (!pump_until(wait_us, [&] { return w_.sensor_ready() || (truth_seen && w_.truth_ready()); }, why,
                    /*one_set=*/true)) {
      if (why == FcExit::kIdle && res.steps == 0) return FcExit::kNoPlant;
      return why;
    }
    if (!w_.sensor_ready()) {
      // The tick's truth pair came and its snapshot did not: the tick is over.
      ++res.truth_only_steps;
      w_.consume();
      if (listener_ != nullptr) listener_->before_step(res.steps);
      fc.step();
      ++res.steps;
      continue;
    }
    // The truth pair follows the snapshot on the bus; step with it, as the in-process run
    // does, unless it does not come (a plant without truth frames). Once the plant has sent a
    // truth pair it sends one every tick, so from then on the step waits for it as long as for
    // the snapshot: a plant stalled by host load between the two must not make the step run
    // early (lockstep would no longer give the in-process frames).
    const std::int64_t truth_wait_us = truth_seen ? idle_us : grace_us;
    if (!pump_until(truth_wait_us, [&] { return w_.truth_ready(); }, why, /*one_set=*/true)) {
      if (why != FcExit::kIdle) return why;
      ++res.truth_grace_expired;
    } else {
      truth_seen = true;
    }
    w_.consume();
    if (listener_ != nullptr) listener_->before_step(res.steps);
    fc.step();
    ++res.steps;
  }
}

FcExit FcDriver::run_realtime(const FcDriverSettings& s, app::FlightTask& fc, FcRealtimeResult& res) {
  FcExit why = FcExit::kIdle;
  const std::int64_t start_us = s.start_timeout_s > 0 ? to_us(s.start_timeout_s) : -1;
  if (!pump_until(start_us, [&] { return w_.sensor_ready(); }, why, /*one_set=*/false)) {
    return why == FcExit::kIdle ? FcExit::kNoPlant : why;
  }
  // Tick 0 is the first complete snapshot; every later deadline is fixed from its arrival.
  const std::uint64_t T = control::kTs_us;
  const std::uint64_t idle_us = s.idle_exit_s > 0 ? static_cast<std::uint64_t>(to_us(s.idle_exit_s)) : 0;
  std::uint64_t deadline = w_.sensor_complete_us + s.phase_us;
  if (listener_ != nullptr) listener_->armed(deadline);  // flight time 0 at the first step
  for (;;) {
    if (!env_.sleep_until_us(deadline)) return FcExit::kSignal;
    const std::uint64_t woke = env_.now_us();
    res.lateness.add(woke > deadline ? woke - deadline : 0);
    pump();
    w_.consume();
    fc.step();
    ++res.steps;
    const std::uint64_t done = env_.now_us();
    if (done > deadline + T) {
      ++res.overruns;
      fc.note_deadline_overrun();  // counted by the failsafe
    }
    deadline += T;
    if (idle_us != 0 && done > w_.last_frame_us + idle_us) return FcExit::kIdle;
  }
}

}  // namespace windhover::tools
