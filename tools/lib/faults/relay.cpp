#include "tools/lib/faults/relay.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/can/dronecan.hpp"
#include "firmware/can/e2e.hpp"
#include "firmware/can/signal_table.hpp"
#include "firmware/control/period.hpp"
#include "tools/lib/canproc/tick_done.hpp"

namespace windhover::tools {
namespace {

using sitl::LinkDirection;

// What the injector did between two readings of its counters.
sitl::FaultCounters operator-(const sitl::FaultCounters& a, const sitl::FaultCounters& b) {
  return {a.frames - b.frames,         a.dropped - b.dropped,       a.delayed - b.delayed,
          a.duplicated - b.duplicated, a.reordered - b.reordered,   a.bitflips - b.bitflips,
          a.frozen - b.frozen,         a.biased - b.biased};
}
void operator+=(sitl::FaultCounters& a, const sitl::FaultCounters& d) {
  a.frames += d.frames;
  a.dropped += d.dropped;
  a.delayed += d.delayed;
  a.duplicated += d.duplicated;
  a.reordered += d.reordered;
  a.bitflips += d.bitflips;
  a.frozen += d.frozen;
  a.biased += d.biased;
}

std::int64_t to_us(double s) { return static_cast<std::int64_t>(std::llround(s * 1e6)); }

bool is_truth_frame(const hal::CanFrame& f) {
  if (f.extended || f.remote || f.error || f.len != can::kE2eFrameLen) return false;
  const std::size_t i = can::frame_index(f.id);
  return i >= can::kSensorFrameCount && i < can::kFrameCount;
}

bool is_raw_command(const hal::CanFrame& f) {
  can::dronecan::RawCommand cmd;
  can::dronecan::TransferInfo info;
  return can::dronecan::decode_raw_command(f, cmd, info) == can::dronecan::Status::kOk;
}

}  // namespace

const char* to_string(RelayExit e) noexcept {
  switch (e) {
    case RelayExit::kIdle: return "idle";
    case RelayExit::kSignal: return "signal";
    case RelayExit::kNoTraffic: return "start_timeout";
    case RelayExit::kPortError: return "port_error";
  }
  return "?";
}

std::uint64_t FaultRelay::flight_time_us() const noexcept {
  if (mode_ == RelayMode::kLockstep) return tick_ * control::kTs_us;
  if (!started_) return 0;
  const std::uint64_t now = clock_.now_us();
  return now > origin_us_ ? now - origin_us_ : 0;
}

void FaultRelay::follow_plant_tick(const hal::CanFrame& f) noexcept {
  if (f.extended || f.remote || f.error || f.len != can::kE2eFrameLen) return;
  const std::size_t i = can::frame_index(f.id);
  if (i == 0) {
    tick_ = tick_seen_ ? last_tick_ + 1 : 0;  // a snapshot begins: presumably the next tick
  } else if (i + 1 == can::kSensorFrameCount) {
    // Its closing frame carries the sample tick (signal B, 24 bits little-endian).
    const std::size_t b = can::kSignalBStartBit / 8u;
    last_tick_ = static_cast<std::uint64_t>(f.data[b]) | (static_cast<std::uint64_t>(f.data[b + 1]) << 8) |
                 (static_cast<std::uint64_t>(f.data[b + 2]) << 16);
    tick_seen_ = true;
    tick_ = last_tick_;
  }
}

void FaultRelay::take(const hal::ReceivedFrame& rf, LinkDirection dir) noexcept {
  RelayDirectionStats& st = stats_[static_cast<int>(dir)];
  any_frame_ = true;
  last_frame_us_ = clock_.now_us();
  if (rf.frame.error) {
    ++st.error_frames;  // the source controller's state, not traffic for the other bus
    return;
  }
  ++st.received;
  if (dir == LinkDirection::kToFlightController) {
    if (!started_) {
      started_ = true;
      origin_us_ = clock_.now_us();
    }
    if (mode_ == RelayMode::kLockstep) follow_plant_tick(rf.frame);
  }
  if (mode_ == RelayMode::kLockstep && dir == LinkDirection::kToFlightController && is_truth_frame(rf.frame)) {
    release(dir);  // what was due goes out first, in order
    ++st.unfaulted;
    send(fc_, rf.frame, st);
    return;
  }
  const sitl::FaultCounters before = inj_.counters();
  inj_.offer(rf.frame, dir, flight_time_us());
  st.faults += inj_.counters() - before;
  release(dir);
  if (mode_ == RelayMode::kLockstep && dir == LinkDirection::kToPlant && is_raw_command(rf.frame)) {
    // The fc has answered the tick; the plant learns it, whatever became of the command.
    if (plant_.send(tick_done_frame()) == hal::SendStatus::kOk) {
      ++st.tick_done;
    } else {
      ++st.send_failures;
    }
  }
}

void FaultRelay::send(hal::CanPort& to, const hal::CanFrame& f, RelayDirectionStats& st) noexcept {
  if (to.send(f) == hal::SendStatus::kOk) {
    ++st.relayed;
  } else {
    ++st.send_failures;
  }
}

void FaultRelay::release(LinkDirection dir) noexcept {
  RelayDirectionStats& st = stats_[static_cast<int>(dir)];
  hal::CanPort& to = dir == LinkDirection::kToFlightController ? fc_ : plant_;
  const std::uint64_t t = flight_time_us();
  hal::CanFrame f;
  while (inj_.release(dir, t, f)) send(to, f, st);
}

std::size_t FaultRelay::pump() noexcept {
  std::size_t n = 0;
  hal::ReceivedFrame rf;
  while (plant_.receive(rf)) {
    take(rf, LinkDirection::kToFlightController);
    ++n;
  }
  while (fc_.receive(rf)) {
    take(rf, LinkDirection::kToPlant);
    ++n;
  }
  // Delayed or held frames whose time has come without new traffic.
  release(LinkDirection::kToFlightController);
  release(LinkDirection::kToPlant);
  return n;
}

std::uint64_t FaultRelay::next_due_us() const noexcept {
  if (mode_ == RelayMode::kLockstep || !started_) return kNever;
  const std::uint64_t due = std::min(inj_.next_due_us(LinkDirection::kToFlightController),
                                     inj_.next_due_us(LinkDirection::kToPlant));
  return due == kNever ? kNever : origin_us_ + due;
}

RelayExit run_relay(FaultRelay& relay, RelayEnv& env, const RelaySettings& s) {
  const std::uint64_t start = env.now_us();
  const std::int64_t start_us = s.start_timeout_s > 0 ? to_us(s.start_timeout_s) : -1;
  const std::int64_t idle_us = s.idle_exit_s > 0 ? to_us(s.idle_exit_s) : -1;
  for (;;) {
    relay.pump();
    if (env.stop_requested()) return RelayExit::kSignal;
    const std::uint64_t now = env.now_us();
    std::int64_t wait = -1;
    if (!relay.any_frame()) {
      if (start_us >= 0) {
        wait = start_us - static_cast<std::int64_t>(now - start);
        if (wait <= 0) return RelayExit::kNoTraffic;
      }
    } else if (idle_us >= 0) {
      const std::uint64_t last = relay.last_frame_us();
      wait = idle_us - static_cast<std::int64_t>(now > last ? now - last : 0);
      if (wait <= 0) return RelayExit::kIdle;
    }
    const std::uint64_t due = relay.next_due_us();
    if (due != FaultRelay::kNever) {
      const auto until_due = static_cast<std::int64_t>(due > now ? due - now : 0);
      wait = wait < 0 ? until_due : std::min(wait, until_due);
    }
    if (!env.wait_readable(wait)) return RelayExit::kPortError;
  }
}

}  // namespace windhover::tools
