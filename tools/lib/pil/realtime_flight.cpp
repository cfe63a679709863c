#include "tools/lib/pil/realtime_flight.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "firmware/can/dronecan.hpp"
#include "hal/mem/memory_bus.hpp"
#include "hal/mem/sim_clock.hpp"
#include "hal/slcan/slcan_codec.hpp"
#include "hal/slcan/tick_stamp.hpp"
#include "sitl/plant_node.hpp"
#include "tools/lib/pil/image_link.hpp"
#include "tools/lib/runner/metrics.hpp"

namespace windhover::tools {

namespace {

using Steady = std::chrono::steady_clock;

constexpr double kCountToSeconds = 1.0 / static_cast<double>(hal::slcan::kTickStampCounts_Hz);

bool raw_command(const hal::CanFrame& f, std::array<std::int16_t, 4>& out) {
  can::dronecan::RawCommand rc;
  can::dronecan::TransferInfo info;
  if (can::dronecan::decode_raw_command(f, rc, info) != can::dronecan::Status::kOk || rc.count < 4) return false;
  for (std::size_t i = 0; i < 4; ++i) out[i] = rc.cmd[i];
  return true;
}

/// The frames the plant put on the bus since the last call, as SLCAN lines.
bool frames_as_text(hal::MemoryBus::Port& port, std::string& text, std::string& error) {
  text.clear();
  hal::ReceivedFrame rf;
  while (port.receive(rf)) {
    hal::slcan::LineBuffer line{};
    const std::size_t n = hal::slcan::encode(rf.frame, line);
    if (n == 0) {
      error = "a plant frame SLCAN cannot carry";
      return false;
    }
    text.append(line.data(), n);
  }
  return true;
}

}  // namespace

RealtimePilResult run_pil_realtime(const Scenario& sc, const QemuOptions& qemu_in,
                                   const RealtimeOptions& o, hal::BusObserver* bus_observer) {
  RealtimePilResult out;
  PilResult& res = out.pil;
  QemuOptions qopt = qemu_in;
  qopt.image_args = image_args(flight_config(sc));
  const std::uint64_t period_us = static_cast<std::uint64_t>(std::llround(control::kTs_s * 1e6));
  const std::uint64_t wall_period_us = period_us * static_cast<std::uint64_t>(o.time_scale);
  if (o.time_scale != 1) qopt.image_args.push_back("timer_period_us=" + std::to_string(wall_period_us));
  ImageLink image;
  const auto t0 = Steady::now();
  if (!image.start(qopt, res.error)) return out;

  hal::SimClock clock;
  hal::MemoryBus bus(clock);
  hal::MemoryBus::Port* plant_port = bus.attach();
  hal::MemoryBus::Port* link_port = bus.attach();  // the image's side of the bus
  const auto rig = std::make_unique<PlantRig>(sc);
  sitl::PlantNode node(rig->plant(), *plant_port, /*publish_truth=*/true);
  bus.set_observer(bus_observer);
  sitl::Plant& plant = rig->plant();
  const double ts = static_cast<double>(period_us) * 1e-6;             // the flight's period
  const double wall_ts = static_cast<double>(wall_period_us) * 1e-6;  // the SysTick's, the plant's
  const std::uint64_t last = last_tick(sc);
  out.period_s = wall_ts;
  out.time_scale = o.time_scale;
  out.plant_phase = o.plant_phase;
  out.ticks.assign(last, RealtimeTick{});
  MetricsAccumulator acc;
  auto sample = [&](std::uint64_t k) {
    const auto ref = trajectory::reference_m(sc.trajectory, static_cast<Real>(static_cast<double>(k) * ts));
    acc.add(plant.state().pos_m, {static_cast<double>(ref[0]), static_cast<double>(ref[1]),
                                  static_cast<double>(ref[2])});
  };
  auto fail = [&](const std::string& why) {
    res.error = why;
    res.image_output = image.output();
    return std::move(out);
  };

  // Sample 0 goes out before "O": the image's first interrupt samples it.
  clock.set_us(0);
  node.publish();
  sample(0);
  std::string text;
  if (!frames_as_text(*link_port, text, res.error)) return fail(res.error);
  if (!image.send_text(text + "O\r", 10.0, res.error)) return fail(res.error);
  const auto open = Steady::now();
  auto since_open = [&open] { return std::chrono::duration<double>(Steady::now() - open).count(); };

  // Where the image's interrupt 1 lies on the host's clock, were its SysTick exactly Ts apart:
  // a period after "O" until the first stamp says better, then the least delayed estimate of
  // the last kPhaseWindow stamps (the host's read delay only ever adds; the window follows a
  // guest clock that drifts from the host's, as it does under -icount).
  constexpr std::size_t kPhaseWindow = 16;
  std::array<double, kPhaseWindow> phase_estimates{};
  std::size_t phase_count = 0;
  double first_interrupt = wall_ts;
  double earliest_interrupt = 0.0;  // the least delayed estimate of the whole run
  bool phased = false;
  hal::CanFrame pending{};  // the last RawCommand, until its stamp names its tick
  bool have_pending = false;
  double pending_arrival = 0.0;
  std::vector<std::string> lines;
  auto take_line = [&](const std::string& line, double arrival) {
    hal::slcan::TickStamp stamp;
    if (hal::slcan::decode_tick_stamp(line, stamp)) {
      if (stamp.tick == 0 || stamp.tick > last) {
        ++out.stamps_beyond;
        have_pending = false;
        return;
      }
      RealtimeTick& t = out.ticks[stamp.tick - 1];
      if (t.stamps++ == 0 && have_pending) {
        t.stamped = true;
        t.command_counts = stamp.command_counts;
        t.dispatch_counts = stamp.dispatch_counts;
        t.arrival_s = pending_arrival;
        std::array<std::int16_t, 4> cmd{};
        if (raw_command(pending, cmd)) res.commands[stamp.tick - 1] = cmd;
        const double interrupt_1 = pending_arrival - static_cast<double>(stamp.command_counts) * kCountToSeconds -
                                   static_cast<double>(stamp.tick - 1) * wall_ts;
        phase_estimates[phase_count++ % kPhaseWindow] = interrupt_1;
        const std::size_t n = std::min(phase_count, kPhaseWindow);
        first_interrupt = *std::min_element(phase_estimates.begin(), phase_estimates.begin() + static_cast<long>(n));
        if (!phased || interrupt_1 < earliest_interrupt) earliest_interrupt = interrupt_1;
        phased = true;
      }
      have_pending = false;
      return;
    }
    hal::CanFrame f;
    if (hal::slcan::decode(line, f) != hal::slcan::DecodeStatus::kOk) {
      ++out.unknown_lines;
      return;
    }
    std::array<std::int16_t, 4> cmd{};
    if (raw_command(f, cmd)) {
      pending = f;
      have_pending = true;
      pending_arrival = arrival;
    }
    link_port->send(f);  // on the plant's bus now; the ESCs take it at the next boundary
  };

  for (std::uint64_t k = 1; k <= last; ++k) {
    double boundary = 0.0;
    for (;;) {
      boundary = first_interrupt + (static_cast<double>(k - 1) + o.plant_phase) * wall_ts;
      const double now = since_open();
      // The plant's clock starts with the image's: no boundary before the first stamp.
      if (phased && now >= boundary) break;
      if (!phased && now > o.start_timeout_s) {
        return fail("the image sent no stamped RawCommand within " + std::to_string(o.start_timeout_s) +
                    " s of \"O\" (an image without timer-mode stamps?)");
      }
      lines.clear();
      if (!image.read_lines(phased ? boundary - now : wall_ts, lines, res.error)) {
        return fail("tick " + std::to_string(k) + ": " + res.error);
      }
      const double arrival = since_open();
      for (const std::string& line : lines) take_line(line, arrival);
    }
    RealtimeTick& tk = out.ticks[k - 1];
    tk.boundary_s = since_open();
    tk.boundary_late_s = tk.boundary_s - boundary;
    tk.at_plant = tk.stamped;
    node.receive();
    node.advance(clock.now_us());
    clock.set_us(k * period_us);
    sample(k);
    if (k == last) break;
    node.publish();
    if (!frames_as_text(*link_port, text, res.error)) return fail("tick " + std::to_string(k) + ": " + res.error);
    if (!image.send_text(text, 10.0, res.error)) {
      return fail("tick " + std::to_string(k) + ": the image reads its UART slower than the plant sends "
                  "(the link carries less than a period's frames per period; --time-scale slows the run): " +
                  res.error);
    }
  }
  out.first_interrupt_s = earliest_interrupt;
  bus.set_observer(nullptr);
  const bool closed = image.close(30.0, res.error);
  res.wall_time_s = std::chrono::duration<double>(Steady::now() - t0).count();
  res.image_output = image.output();
  res.image_counters = image.counters();
  if (!closed) return out;
  RunResult& r = res.run;
  r.metrics = acc.result();
  image_counters_to_run(res.image_counters, r);
  r.plant = node.counters();
  r.esc_timeouts = node.escs().timeouts();
  r.bus_frames = bus.frames_sent();
  r.rx_overflows += plant_port->rx_overflows() + link_port->rx_overflows();
  r.ticks = last + 1;
  r.ground = plant.ground();
  res.ok = true;
  return out;
}

namespace {

RealtimeSummary::Stats stats_of(std::vector<double> v) {
  RealtimeSummary::Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&v](double q) {
    const std::size_t i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) ;
    return v[std::min(v.size() - 1, i == 0 ? 0 : i - 1)];  // nearest rank
  };
  s.min = v.front();
  s.p50 = at(0.5);
  s.p99 = at(0.99);
  s.p999 = at(0.999);
  s.max = v.back();
  return s;
}

}  // namespace

RealtimeSummary summarise(const RealtimePilResult& r) {
  RealtimeSummary s;
  s.ticks = r.ticks.size();
  const double period_counts = r.period_s * static_cast<double>(hal::slcan::kTickStampCounts_Hz);
  std::vector<double> latency, dispatch, jitter, late;
  double prev_interrupt = 0.0;
  bool have_prev = false;
  double last_interrupt = 0.0;
  std::uint64_t last_n = 0;
  for (std::size_t i = 0; i < r.ticks.size(); ++i) {
    const RealtimeTick& t = r.ticks[i];
    if (t.boundary_s >= 0.0) {
      late.push_back(t.boundary_late_s * 1e6);
      // Its sensors went out after the next interrupt had sampled.
      if (t.boundary_late_s > (1.0 - r.plant_phase) * r.period_s) ++s.late_boundaries;
    }
    if (t.stamps > 1) ++s.repeated;
    if (!t.stamped) {
      ++s.missed;
      have_prev = false;
      continue;
    }
    const bool late_command = static_cast<double>(t.command_counts) >= period_counts;
    if (late_command) ++s.late_commands;
    if (!t.at_plant) ++s.late_at_plant;
    if (!late_command && t.at_plant) ++s.on_time;
    latency.push_back(static_cast<double>(t.command_counts) * kCountToSeconds * 1e6);
    dispatch.push_back(static_cast<double>(t.dispatch_counts) * kCountToSeconds * 1e6);
    const double interrupt = t.arrival_s - static_cast<double>(t.command_counts) * kCountToSeconds;
    if (have_prev) jitter.push_back(std::abs(interrupt - prev_interrupt - r.period_s) * 1e6);
    prev_interrupt = interrupt;
    have_prev = true;
    last_interrupt = interrupt;
    last_n = i + 1;
  }
  s.command_latency_us = stats_of(latency);
  s.dispatch_us = stats_of(dispatch);
  s.interval_jitter_us = stats_of(jitter);
  s.boundary_late_us = stats_of(late);
  if (last_n > 0) {
    s.drift_us = (last_interrupt - (r.first_interrupt_s + static_cast<double>(last_n - 1) * r.period_s)) * 1e6;
  }
  return s;
}

}  // namespace windhover::tools
