#include "tools/lib/canproc/plant_driver.hpp"

#include <cmath>

#include "firmware/control/period.hpp"

#include "firmware/can/dronecan.hpp"
#include "firmware/trajectory/trajectory.hpp"
#include "tools/lib/canproc/tick_done.hpp"

namespace windhover::tools {
namespace {
namespace dc = can::dronecan;
std::int64_t ms_to_us(double ms) { return static_cast<std::int64_t>(std::llround(ms * 1000.0)); }
}  // namespace

const char* to_string(PlantOutcome o) noexcept {
  switch (o) {
    case PlantOutcome::kFlown: return "flown";
    case PlantOutcome::kNoFc: return "no_flight_controller";
    case PlantOutcome::kSignal: return "signal";
    case PlantOutcome::kPortError: return "port_error";
  }
  return "?";
}

void PlantFlight::sample(std::uint64_t k) {
  const double t_s = static_cast<double>(k) * control::kTs_s;
  metrics.add(plant.state().pos_m, trajectory::reference_m(scenario.trajectory, t_s));
  ticks = k + 1;
}

void PlantFlight::apply_and_integrate(std::uint64_t k, std::uint64_t esc_now_us,
                                      std::uint64_t command_stamp_us) {
  const std::uint64_t before = node.counters().commands;
  node.receive();
  if (node.counters().commands != before) last_applied_command_us = command_stamp_us;
  node.advance(esc_now_us);
  if (node.escs().timed_out() && !motors_stopped) {
    motors_stopped = true;
    motors_stopped_us = esc_now_us;
    stop_after_last_command_us = esc_now_us - last_applied_command_us;
    stopped_at_tick = k;
  }
  if (!node.escs().timed_out()) motors_stopped = false;
}

void PlantDriver::on_frame(const hal::ReceivedFrame& rf) noexcept {
  w_.last_frame_us = rf.timestamp_us;
  if (rf.frame.error && errors_ != nullptr) errors_->on_error_frame(rf.frame);
  if (is_tick_done(rf.frame)) {
    ++w_.tick_done;
    return;
  }
  dc::RawCommand cmd;
  dc::TransferInfo info;
  if (dc::decode_raw_command(rf.frame, cmd, info) == dc::Status::kOk) {
    ++w_.raw_commands;
    w_.last_command_us = rf.timestamp_us;
    return;
  }
  dc::NodeStatus ns;
  if (dc::decode_node_status(rf.frame, ns, info) == dc::Status::kOk) {
    ++w_.node_status;
    w_.last_uptime_s = ns.uptime_sec;
    w_.last_health = ns.health;
    w_.last_node = info.source_node;
  }
}

void PlantDriver::pump() noexcept {
  q_.pump([this](const hal::ReceivedFrame& rf) { on_frame(rf); });
}

// Pumps frames until an answer beyond `have` arrived or timeout_us passes (0: just drain).
bool PlantDriver::wait_for_command(std::uint64_t have, std::int64_t timeout_us, PlantOutcome& fail) {
  const std::uint64_t start = env_.now_us();
  for (;;) {
    pump();
    if (answers() > have) return true;
    if (env_.stop_requested()) {
      fail = PlantOutcome::kSignal;
      return false;
    }
    const std::int64_t left = timeout_us - static_cast<std::int64_t>(env_.now_us() - start);
    if (left <= 0) return false;
    if (!env_.wait_readable(left)) {
      fail = PlantOutcome::kPortError;
      return false;
    }
  }
}

void PlantDriver::linger(std::int64_t linger_us) {
  const std::uint64_t give_up = env_.now_us() + 2'000'000;
  while (!env_.stop_requested() && env_.now_us() < give_up) {
    const std::uint64_t before = env_.now_us();
    if (!env_.wait_readable(linger_us)) return;
    if (q_.pump([this](const hal::ReceivedFrame& rf) { on_frame(rf); }) == 0 &&
        env_.now_us() - before >= static_cast<std::uint64_t>(linger_us)) {
      return;  // quiet for linger_us
    }
  }
}

PlantOutcome PlantDriver::run_lockstep(const PlantDriverSettings& s, PlantFlight& f,
                                       hal::SimClock& clock, PlantLockstepStats& st) {
  const std::uint64_t T = control::kTs_us;
  const std::uint64_t last = last_tick(f.scenario);
  const std::int64_t step_timeout_us = ms_to_us(s.step_timeout_ms);
  bool fc_lost = false;
  lockstep_ = true;
  for (std::uint64_t k = 0;; ++k) {
    clock.set_us(k * T);
    f.node.publish();
    f.sample(k);
    const std::uint64_t have = answers();
    PlantOutcome fail = PlantOutcome::kFlown;
    if (k == last) {
      // The fc answers the last snapshot too; wait for it so both logs end the same way.
      if (!fc_lost && wait_for_command(have, step_timeout_us, fail)) ++st.final_answers;
      return fail;
    }
    bool got = false;
    if (k == 0) {
      // Pre-flight: repeat the first snapshot (fresh counter) until a flight controller
      // answers, so the fc may be started before or after the plant.
      const std::uint64_t give_up = env_.now_us() + static_cast<std::uint64_t>(s.start_timeout_s * 1e6);
      for (;;) {
        ++st.preflight_publishes;
        got = wait_for_command(have, ms_to_us(s.start_repeat_ms), fail);
        if (got) break;
        if (fail != PlantOutcome::kFlown) return fail;
        if (env_.now_us() >= give_up) return PlantOutcome::kNoFc;
        f.node.publish();
      }
    } else if (!fc_lost) {
      got = wait_for_command(have, step_timeout_us, fail);
      if (fail != PlantOutcome::kFlown) return fail;
      if (!got) {
        ++st.command_timeouts;
        fc_lost = true;
        std::fprintf(diag_,
                     "%s: no rotor command for tick %llu within %.0f ms: flight controller lost; "
                     "flying on without waiting (the ESCs time out)\n",
                     program_, static_cast<unsigned long long>(k), s.step_timeout_ms);
      }
    } else {
      got = wait_for_command(have, 0, fail);  // drain only; resume lockstep if it is back
      if (fail != PlantOutcome::kFlown) return fail;
      if (got) {
        fc_lost = false;
        ++st.fc_returns;
        std::fprintf(diag_, "%s: rotor commands again at tick %llu: back in lockstep\n", program_,
                     static_cast<unsigned long long>(k));
      }
    }
    if (!got) ++st.ticks_without_command;
    // Commands are stamped with the simulated time of the tick that received them.
    f.apply_and_integrate(k, clock.now_us(), clock.now_us());
  }
}

PlantOutcome PlantDriver::run_realtime(const PlantDriverSettings& s, PlantFlight& f,
                                       PlantRealtimeStats& st) {
  const std::uint64_t T = control::kTs_us;
  const std::uint64_t last = last_tick(f.scenario);
  const std::uint64_t start = env_.now_us() + 1000;
  const std::uint64_t give_up = start + static_cast<std::uint64_t>(s.start_timeout_s * 1e6);
  // Pre-flight: the vehicle is held at its initial state and its snapshot published every
  // period until the first command; that period becomes tick 0.
  std::uint64_t t0 = start;
  PlantOutcome fail = PlantOutcome::kFlown;
  for (;; t0 += T) {
    if (!env_.sleep_until_us(t0)) return PlantOutcome::kSignal;
    const std::uint64_t have = w_.raw_commands;
    f.node.publish();
    ++st.preflight_publishes;
    if (!env_.sleep_until_us(t0 + s.window_us)) return PlantOutcome::kSignal;
    if (wait_for_command(have, 0, fail)) break;
    if (fail != PlantOutcome::kFlown) return fail;
    if (env_.now_us() >= give_up) return PlantOutcome::kNoFc;
  }
  std::uint64_t have = w_.raw_commands - 1;  // tick 0's command is in
  if (listener_ != nullptr) listener_->armed(t0);  // flight time 0 at tick 0
  for (std::uint64_t k = 0;; ++k) {
    const std::uint64_t tk = t0 + k * T;
    if (k > 0) {
      if (!env_.sleep_until_us(tk)) return PlantOutcome::kSignal;
      const std::uint64_t woke = env_.now_us();
      st.publish.add(woke > tk ? woke - tk : 0);
      have = w_.raw_commands;
      f.node.publish();
    }
    f.sample(k);
    if (k == last) return PlantOutcome::kFlown;
    if (k > 0) {
      const std::uint64_t wk = tk + s.window_us;
      if (!env_.sleep_until_us(wk)) return PlantOutcome::kSignal;
      const std::uint64_t woke = env_.now_us();
      st.window.add(woke > wk ? woke - wk : 0);
      wait_for_command(have, 0, fail);
      if (fail != PlantOutcome::kFlown) return fail;
    }
    if (w_.raw_commands == have) ++st.stale_ticks;
    // The ESCs age commands on the driver's clock, by receive time.
    f.apply_and_integrate(k, env_.now_us(), w_.last_command_us);
  }
}

}  // namespace windhover::tools
