#include "tools/lib/pil/pil_flight.hpp"

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>


#include "firmware/can/dronecan.hpp"
#include "firmware/image/image_config.hpp"
#include "hal/mem/memory_bus.hpp"
#include "hal/mem/sim_clock.hpp"
#include "sitl/plant_node.hpp"
#include "tools/lib/pil/image_link.hpp"
#include "tools/lib/runner/metrics.hpp"

namespace windhover::tools {

namespace {

std::string hex_bits(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIX64, bits);
  return buf;
}

bool raw_command(const hal::CanFrame& f, std::array<std::int16_t, 4>& out) {
  can::dronecan::RawCommand rc;
  can::dronecan::TransferInfo info;
  if (can::dronecan::decode_raw_command(f, rc, info) != can::dronecan::Status::kOk) return false;
  if (rc.count < 4) return false;
  for (std::size_t i = 0; i < 4; ++i) out[i] = rc.cmd[i];
  return true;
}

}  // namespace

std::vector<std::string> image_args(const app::FlightConfig& cfg) {
  std::vector<std::string> a = {"trajectory=" + std::string(trajectory::name(cfg.trajectory)),
                                "estimator=" + std::string(estimation::name(cfg.estimator)),
                                "seed=" + std::to_string(cfg.estimators.seed),
                                std::string("reversible=") + (cfg.vehicle.reversible_rotors ? "1" : "0")};
  for (const board::VehicleField& f : board::kVehicleFields) {
    a.push_back(std::string(f.key) + "=" + hex_bits(static_cast<double>(cfg.vehicle.*f.member)));
  }
  a.push_back(std::string("mass_handover=") + (cfg.mass_handover ? "1" : "0"));
  a.push_back("bootstrap=" + std::string(estimation::name(cfg.estimators.bootstrap)));
  if (cfg.nav.enabled) {  // real sensors (the ideal command line stays as it was)
    a.push_back("nav=1");
    a.push_back("nav_horizon=" + std::to_string(cfg.nav.horizon_periods));
    for (const board::NavField& f : board::kNavFields) {
      a.push_back(std::string(f.key) + "=" + hex_bits(board::nav_field(cfg.nav, f.slot)));
    }
  }
  // The learning's schedule field by field, so any scenario's cut reaches the image exactly.
  const estimation::BankConfig& b = cfg.estimators;
  for (const board::ScheduleField& f : board::kScheduleFields) {
    long v = 0;
    switch (f.field) {
      case board::ScheduleField::kUnits: v = b.batch_units_per_tick; break;
      case board::ScheduleField::kRows: v = b.batch_schedule.accumulate_rows; break;
      case board::ScheduleField::kTrialRows: v = b.batch_schedule.trial_rows; break;
      case board::ScheduleField::kFactorMacs: v = b.batch_schedule.factor_macs; break;
      case board::ScheduleField::kTickBudget: v = b.batch_schedule.tick_budget; break;
      case board::ScheduleField::kOnlineTrials: v = b.online_trials_per_tick; break;
    }
    a.push_back(std::string(f.key) + "=" + std::to_string(v));
  }
  return a;
}

PilResult run_pil(const Scenario& sc, const QemuOptions& qemu_in, double tick_timeout_s,
                  hal::BusObserver* bus_observer) {
  PilResult res;
  QemuOptions qopt = qemu_in;
  qopt.image_args = image_args(flight_config(sc));
  ImageLink image;
  const auto t0 = std::chrono::steady_clock::now();
  if (!image.start(qopt, res.error)) return res;

  hal::SimClock clock;
  hal::MemoryBus bus(clock);
  hal::MemoryBus::Port* plant_port = bus.attach();
  hal::MemoryBus::Port* link_port = bus.attach();  // the image's side of the bus
  const auto rig = std::make_unique<PlantRig>(sc);
  sitl::PlantNode node(rig->plant(), *plant_port, /*publish_truth=*/true);
  bus.set_observer(bus_observer);
  sitl::Plant& plant = rig->plant();
  const std::uint64_t period_us = static_cast<std::uint64_t>(std::llround(control::kTs_s * 1e6));
  const std::uint64_t last = last_tick(sc);
  MetricsAccumulator acc;
  std::vector<hal::CanFrame> burst;
  std::vector<hal::CanFrame> answer;
  for (std::uint64_t k = 0;; ++k) {
    clock.set_us(k * period_us);
    node.publish();
    const double t_s = static_cast<double>(k) * static_cast<double>(control::kTs_s);
    const auto ref = trajectory::reference_m(sc.trajectory, static_cast<Real>(t_s));
    acc.add(plant.state().pos_m, {static_cast<double>(ref[0]), static_cast<double>(ref[1]),
                                  static_cast<double>(ref[2])});
    if (k == last) break;
    burst.clear();
    hal::ReceivedFrame rf;
    while (link_port->receive(rf)) burst.push_back(rf.frame);  // the plant sends no error frames
    if (!image.tick(burst, answer, tick_timeout_s, res.error)) {
      res.error = "tick " + std::to_string(k) + ": " + res.error;
      res.image_output = image.output();
      return res;
    }
    for (const hal::CanFrame& f : answer) {
      std::array<std::int16_t, 4> cmd{};
      if (raw_command(f, cmd)) res.commands[k] = cmd;
      link_port->send(f);
    }
    node.receive();
    node.advance(clock.now_us());
  }
  bus.set_observer(nullptr);
  const bool closed = image.close(30.0, res.error);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.image_output = image.output();
  res.image_counters = image.counters();
  if (!closed) return res;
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
  return res;
}

void image_counters_to_run(const std::map<std::string, std::uint64_t>& c, RunResult& r) {
  auto get = [&](const char* key) {
    const auto it = c.find(key);
    return it == c.end() ? std::uint64_t{0} : it->second;
  };
  r.fc.snapshots = get("snapshots");
  r.fc.missed_snapshots = get("missed_snapshots");
  r.fc.rejected_frames = get("rejected_frames");
  r.fc.foreign_frames = get("foreign_frames");
  r.fc.tilt_singular = get("tilt_singular");
  r.fc.roll_guarded = get("roll_guarded");
  r.fc.pitch_guarded = get("pitch_guarded");
  r.fc.saturated_rotors = get("saturated_rotors");
  r.fc.clipped_commands = get("clipped_commands");
  r.fc.send_failures = get("send_failures");
  r.estimator_resets = get("estimator_resets");
  r.rx_overflows = get("slcan_rx_overflows");
}

namespace {
class CommandRecorder final : public RunObserver {
 public:
  void on_tick(const TickRecord& rec) override {
    if (rec.fc != nullptr && rec.fc->commanded) commands[rec.tick] = rec.fc->esc_cmd;
  }
  std::map<std::uint64_t, std::array<std::int16_t, 4>> commands;
};
}  // namespace

std::map<std::uint64_t, std::array<std::int16_t, 4>> sitl_commands(const Scenario& sc,
                                                                  RunResult& result) {
  CommandRecorder rec;
  result = run_scenario(sc, &rec);
  return rec.commands;
}

}  // namespace windhover::tools
