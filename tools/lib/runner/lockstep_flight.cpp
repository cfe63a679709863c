#include "tools/lib/runner/lockstep_flight.hpp"

#include <cmath>

#include <memory>

#include "firmware/app/flight_task.hpp"
#include "firmware/can/dronecan.hpp"
#include "firmware/can/status_frame.hpp"
#include "firmware/control/period.hpp"
#include "sitl/sensors/rotation.hpp"

namespace windhover::tools {

namespace {
/// The EKF's estimate of each tick against the plant's state at that tick.
class NavErrorAccumulator {
 public:
  void add(const app::NavInput& in, const sitl::State& truth, std::uint64_t tick) noexcept {
    if (!in.enabled() || !in.initialised()) return;
    const std::uint32_t flags = in.ekf().health().flags;
    if (flags != 0 && !flagged_) {
      flagged_ = true;
      first_flag_tick_ = tick;
    }
    flags_seen_ |= flags;
    const nav::NavState& s = in.ekf().state();
    double dp = 0.0, dv = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      const double ep = static_cast<double>(s.pos_m[i]) - truth.pos_m[i];
      const double ev = static_cast<double>(s.vel_mps[i]) - truth.vel_mps[i];
      dp += ep * ep;
      dv += ev * ev;
    }
    // The rotation between the estimate and the plant's body frame (docs/model.md "Frames").
    const nav::Mat3 r = nav::rotation(s.att);
    sitl::Mat3 est{};
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j) est[i][j] = static_cast<double>(r[i][j]);
    const sitl::Vec3 e = sitl::log_so3(sitl::mul(sitl::transpose(sitl::attitude_dcm(truth.att_rad)), est));
    const double att_deg = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) * 57.29577951308232;
    sum_p2_ += dp;
    sum_v2_ += dv;
    sum_a2_ += att_deg * att_deg;
    max_p_ = std::fmax(max_p_, std::sqrt(dp));
    max_a_ = std::fmax(max_a_, att_deg);
    ++n_;
  }
  [[nodiscard]] NavMetrics result(const app::NavInput& in) const noexcept {
    NavMetrics m;
    m.enabled = in.enabled();
    m.samples = n_;
    if (n_ > 0) {
      const auto n = static_cast<double>(n_);
      m.pos_rms_m = std::sqrt(sum_p2_ / n);
      m.vel_rms_mps = std::sqrt(sum_v2_ / n);
      m.att_rms_deg = std::sqrt(sum_a2_ / n);
    }
    m.pos_max_m = max_p_;
    m.att_max_deg = max_a_;
    m.health_flags = in.ekf().health().flags;
    m.health_flags_seen = flags_seen_;
    m.flagged = flagged_;
    m.first_flag_tick = first_flag_tick_;
    m.degraded_ticks = in.counters().degraded_ticks;
    const app::NavInputCounters& c = in.counters();
    m.unhealthy_ticks = c.unhealthy_ticks;
    m.imu_intervals = c.imu;
    m.refused_imu = c.refused_imu;
    m.held_imu = c.held_imu;
    m.bad_messages = c.bad_messages;
    m.dropped_samples = c.dropped_samples;
    static_assert(nav::kSensors == 4, "NavMetrics::sensors holds the EKF's four");
    for (std::size_t i = 0; i < m.sensors.size(); ++i) {
      const nav::SensorCounters& e = in.ekf().counters().sensor[i];
      m.sensors[i] = {e.received, e.fused, e.rejected_gate, e.rejected_late, e.rejected_input, e.resets};
    }
    return m;
  }

 private:
  double sum_p2_ = 0.0, sum_v2_ = 0.0, sum_a2_ = 0.0, max_p_ = 0.0, max_a_ = 0.0;
  std::uint64_t n_ = 0;
  bool flagged_ = false;
  std::uint64_t first_flag_tick_ = 0;
  std::uint32_t flags_seen_ = 0;
};
}  // namespace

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
  NavErrorAccumulator nav;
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
    nav.add(fc_->nav(), rec.state, k);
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
  result_.nav = nav.result(fc_->nav());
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
