#include "tools/lib/runner/lockstep_flight.hpp"

#include <cmath>

#include <memory>

#include "firmware/app/flight_task.hpp"
#include "firmware/can/dronecan.hpp"
#include "firmware/can/status_frame.hpp"
#include "firmware/control/period.hpp"

namespace windhover::tools {

// Same construction order as run_scenario: the plant's port is attached first, then the flight
// task's (port order decides delivery order on the bus, hence the trace).
LockstepFlight::LockstepFlight(const Scenario& sc)
    : sc_(sc),
      bus_(clock_),
      plant_port_(bus_.attach()),
      fc_port_(bus_.attach()),
      injector_(sc.faults, sc.seed),
      fc_link_(*fc_port_, injector_, clock_, sitl::LinkDirection::kToPlant),
      auditor_(fc_link_, sc.vehicle.reversible_rotors),
      rig_(sc),
      node_(rig_.plant(), *plant_port_, /*publish_truth=*/true),
      fc_(std::make_unique<app::FlightTask>(flight_config(sc), auditor_)) {}

LockstepFlight::~LockstepFlight() = default;

hal::SendStatus CommandAuditor::send(const hal::CanFrame& frame) noexcept {
  check(frame);
  return inner_.send(frame);
}

void CommandAuditor::check(const hal::CanFrame& frame) noexcept {
  can::dronecan::RawCommand cmd;
  can::dronecan::TransferInfo info;
  if (frame.extended &&
      can::dronecan::decode_raw_command(frame, cmd, info) == can::dronecan::Status::kOk) {
    ++audit_.commands;
    bool ok = cmd.count == 4;
    for (std::size_t i = 0; i < cmd.count && i < cmd.cmd.size(); ++i) {
      const int c = cmd.cmd[i];
      if (c > 8191 || c < -8191 || (!reversible_ && c < 0)) ok = false;
    }
    if (!ok) ++audit_.out_of_range;
    return;
  }
  can::FcStatus st;
  std::uint8_t counter = 0;
  if (can::decode_fc_status(frame, st, counter) == can::RxStatus::kOkFirst) {
    ++audit_.status_frames;
    if (st.level > 3) ++audit_.out_of_range;
    return;
  }
  can::dronecan::NodeStatus ns;
  if (can::dronecan::decode_node_status(frame, ns, info) == can::dronecan::Status::kOk) return;
  ++audit_.out_of_range;  // the flight task sent something nobody can decode
}

RunResult LockstepFlight::run(RunObserver* observer, hal::BusObserver* bus_observer) {
  if (ran_) return result_;
  ran_ = true;
  bus_.set_observer(bus_observer);
  sitl::Plant& plant = rig_.plant();
  const std::uint64_t last = last_tick(sc_);
  MetricsAccumulator acc;
  for (std::uint64_t k = 0;; ++k) {
    clock_.set_us(k * control::kTs_us);
    node_.publish();
    TickRecord rec;
    rec.tick = k;
    rec.t_s = static_cast<double>(k) * control::kTs_s;
    rec.state = plant.state();
    rec.reference_m = trajectory::reference_m(sc_.trajectory, rec.t_s);
    rec.truth = plant.truth();
    acc.add(rec.state.pos_m, rec.reference_m);
    if (k == last) {
      if (observer != nullptr) observer->on_tick(rec);
      break;
    }
    fc_->step();
    rec.fc = &fc_->telemetry();
    if (observer != nullptr) observer->on_tick(rec);
    fc_link_.flush();  // delayed commands whose time has come
    node_.receive();
    node_.advance(clock_.now_us());
  }
  bus_.set_observer(nullptr);
  result_.metrics = acc.result();
  result_.fc = fc_->counters();
  result_.plant = node_.counters();
  result_.esc_timeouts = node_.escs().timeouts();
  result_.bus_frames = bus_.frames_sent();
  result_.rx_overflows = plant_port_->rx_overflows() + fc_port_->rx_overflows();
  result_.ticks = last + 1;
  result_.ground = plant.ground();
  result_.estimators = fc_->estimator().bank().snapshot_counters();
  for (const estimation::EstimatorCounters* c :
       {&result_.estimators.mass, &result_.estimators.dist_x, &result_.estimators.dist_y}) {
    result_.estimator_resets += c->resets_non_finite + c->resets_divergence + c->resets_mu_limit;
  }
  result_.failsafe = fc_->guard().failsafe();
  result_.guard = fc_->guard().counters();
  result_.faults = injector_.counters();
  result_.audit = auditor_.audit();
  result_.audit.non_finite_outputs = fc_->guard().counters().non_finite_outputs;
  result_.baseline = fc_->estimator().baseline_counters();
  for (const estimation::BaselineChannelCounters* c :
       {&result_.baseline.mass, &result_.baseline.dist_x, &result_.baseline.dist_y}) {
    result_.estimator_resets += c->resets_non_finite;
  }
  return result_;
}

RunResult run_scenario(const Scenario& sc, RunObserver* observer, hal::BusObserver* bus_observer) {
  // On the heap: the flight task carries the estimators' training workspace (~300 KiB).
  const auto flight = std::make_unique<LockstepFlight>(sc);
  return flight->run(observer, bus_observer);
}

}  // namespace windhover::tools
