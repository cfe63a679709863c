#include "firmware/app/flight_task.hpp"

#include <cmath>

#include "firmware/can/esc_scaling.hpp"
#include "firmware/can/status_frame.hpp"
#include "firmware/control/bumpless.hpp"

namespace windhover::app {

namespace {
estimation::BankConfig bank_config(const FlightConfig& c) noexcept {
  estimation::BankConfig b = c.estimators;
  b.vehicle = c.vehicle;
  return b;
}

/// The baselines' settings by their rules (docs/estimators.md): the observer bandwidth of each
/// axis from that axis's position-loop gains; RLS forgetting from the neural windows.
estimation::DobConfig dob_config(const FlightConfig& c) noexcept {
  estimation::DobConfig d;
  d.ts_s = control::kTs_s;
  const control::PidGains* axes[3] = {&c.gains.x, &c.gains.y, &c.gains.z};
  for (std::size_t i = 0; i < 3; ++i) {
    d.bandwidth_radps[i] = estimation::dob_bandwidth_rule_radps(axes[i]->kp, axes[i]->kd, d.ts_s);
  }
  return d;
}

/// The codec decodes in double (the wire contract); the flight code works in Real.
std::array<Real, 3> to_real(const std::array<double, 3>& v) noexcept {
  return {static_cast<Real>(v[0]), static_cast<Real>(v[1]), static_cast<Real>(v[2])};
}
std::array<double, 3> to_double(const std::array<Real, 3>& v) noexcept {
  return {static_cast<double>(v[0]), static_cast<double>(v[1]), static_cast<double>(v[2])};
}

bool finite(const control::ControlVector& u, const control::RotorSpeeds& w) noexcept {
  for (const Real v : u) {
    if (!std::isfinite(v)) return false;
  }
  for (const Real v : w) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

/// Protection resets of the neural estimators so far (the failsafe watches their rate).
std::uint32_t network_resets(const estimation::EstimatorSlot& slot) noexcept {
  if (slot.mode() != estimation::Mode::kNeuro) return 0;
  const estimation::BankCounters b = slot.bank().snapshot_counters();
  std::uint32_t n = 0;
  for (const estimation::EstimatorCounters* c : {&b.mass, &b.dist_x, &b.dist_y}) {
    n += static_cast<std::uint32_t>(c->resets_non_finite + c->resets_divergence + c->resets_mu_limit);
  }
  return n;
}
}  // namespace

FlightTask::FlightTask(const FlightConfig& config, hal::CanPort& port) noexcept
    : cfg_(config),
      port_(port),
      // A lost frame costs its own signals for one period, not the snapshot (the hold rule:
      // docs/can-protocol.md, "Frames lost from a snapshot").
      sensors_(2, can::FrameSetReceiver::kDefaultMaxSetSpan_us,
               can::SignalHold{static_cast<double>(control::kTs_s)}),
      nav_(config.nav),
      estimator_(config.estimator, bank_config(config), dob_config(config)),
      guard_(config.failsafe, static_cast<double>(control::kTs_s)),
      pid_x_(config.gains.x, control::kTs_s),
      pid_y_(config.gains.y, control::kTs_s),
      pid_z_(config.gains.z, control::kTs_s),
      position_law_(config.vehicle),
      attitude_(config.vehicle, config.gains, control::kTs_s),
      hold_({config.hold_descent_mps, config.hold_velocity_gain_ps,
             config.hold_velocity_integral_ps2},
            control::kTs_s),
      periods_(config.vehicle.omega_max_radps) {}

void FlightTask::drain_port() noexcept {
  hal::ReceivedFrame rf;
  while (port_.receive(rf)) {
    can::RxStatus st = sensors_.on_frame(rf);
    if (st == can::RxStatus::kUnknownId) st = truth_.on_frame(rf);
    if (st == can::RxStatus::kUnknownId && nav_.on_frame(rf)) continue;  // sensor messages
    if (st == can::RxStatus::kUnknownId) {
      ++cnt_.foreign_frames;
    } else if (!can::accepted(st)) {
      ++cnt_.rejected_frames;
    }
  }
  can::TruthSample truth;
  if (truth_.take(truth)) {
    const std::array<Real, 3> dist = to_real(truth.dist_mps2);
    estimator_.set_truth({static_cast<Real>(truth.mass_kg), dist[0], dist[1], dist[2]});
  }
}

void FlightTask::step() noexcept {
  if (probe_ != nullptr) probe_->begin_tick();
  control_part();
  (void)learning_part();
  if (probe_ != nullptr) probe_->end_tick();
}

bool FlightTask::learning_part() noexcept {
  const PeriodJob* job = learning_.front();  // learnt in its slot, released at the end
  if (job == nullptr) return false;
  // Above nominal the failsafe has stopped the learning: no offline units on held ticks either.
  estimator_.learn(job->estimator, job->offline_on_hold);
  if (job->nav_update) nav_.update();  // the EKF's horizon and covariance, after the command
  learning_.release();
  return true;
}

void FlightTask::control_part() noexcept {
  // The learning of an earlier period still under way (pre-empted: its job holds its slot) or
  // waiting: counted; this tick's estimates come from the weights last published.
  if (!learning_.empty()) ++cnt_.learning_behind;
  hal::enter_stage(probe_, hal::Stage::kDecode);
  drain_port();
  tel_.tick = tick_;
  tel_.t_s = static_cast<Real>(tick_) * control::kTs_s;
  tel_.commanded = false;
  tel_.priming = false;

  can::SensorSample sample;
  // Real sensors: the EKF's estimate in the snapshot's place (nav_input.hpp).
  bool got = false;
  if (nav_.enabled()) {
    hal::enter_stage(probe_, hal::Stage::kNavPredictOutput);
    got = nav_.take(sample);
    hal::enter_stage(probe_, hal::Stage::kDecode);
  } else {
    got = sensors_.take(sample);
  }
  if (got) {
    ++cnt_.snapshots;
  } else {
    ++cnt_.missed_snapshots;
  }
  safety::TickObservation health;
  health.estimator_resets_total = network_resets(estimator_);
  health.nav_degraded = nav_.degraded();
  health.estimates_finite = std::isfinite(tel_.estimates.mass_kg) &&
                            std::isfinite(tel_.estimates.dist_x_mps2) &&
                            std::isfinite(tel_.estimates.dist_y_mps2);
  const safety::TickPlan plan =
      guard_.plan(tick_, got ? &sample : nullptr, sensors_.counters(), health);
  tel_.source = plan.source;
  tel_.level = plan.level;
  tel_.learned = false;
  if (plan.source != safety::Source::kNone) {
    control(plan);
  } else {
    periods_.skip();  // before the first snapshot: silence
  }
  if (plan.level_changed ||
      (plan.level != safety::Level::kNominal && cfg_.failsafe_status_every_ticks != 0 &&
       tick_ % cfg_.failsafe_status_every_ticks == 0)) {
    send_failsafe_status();
  }
  hal::enter_stage(probe_, hal::Stage::kEncode);
  if (cfg_.status_every_ticks != 0 && tick_ % cfg_.status_every_ticks == 0) send_node_status();
  // The command is out: the period's learning (online LM, offline training units) goes to the
  // learning part. Nothing the command depended on changes, so the command's latency is the
  // tick up to here (docs/timing.md, "Learning after the command").
  if (background_learning_) nav_.update();
  PeriodJob* job = learning_.claim();  // filled in place: one copy of the period's data
  if (job != nullptr) {
    estimator_.take_job(job->estimator);
    job->offline_on_hold = plan.level == safety::Level::kNominal;
    job->nav_update = !background_learning_;
    learning_.commit();
  } else {
    estimator_.take_job();  // dropped
    ++cnt_.learning_dropped;
  }
  ++tick_;
}

void FlightTask::control(const safety::TickPlan& plan) noexcept {
  const can::SensorSample& sample = plan.sample;
  const struct {
    std::array<Real, 3> pos_m, vel_mps, acc_mps2, att_rad, rate_radps;
  } s{to_real(sample.pos_m), to_real(sample.vel_mps), to_real(sample.acc_mps2),
      to_real(sample.att_rad), to_real(sample.rate_radps)};
  const std::array<Real, 3> ref =
      to_real(trajectory::reference_m(cfg_.trajectory, static_cast<double>(tel_.t_s)));
  // The period [t_{i-1}, t_i] that just ended, if this task observed and commanded it. Learning
  // stops with the failsafe: from nominal data only, into trusted networks.
  const bool learn = plan.learn && plan.level == safety::Level::kNominal;
  const estimation::PeriodData* period =
      learn ? periods_.end(s.acc_mps2, s.att_rad[0], s.att_rad[1]) : nullptr;
  estimation::Estimates est = estimator_.estimate(period);  // learnt at the end of step()
  if (guard_.failsafe().nominal_estimates()) {
    est = {cfg_.vehicle.mass_kg, Real(0.0), Real(0.0), false};  // the model's values
  }
  tel_.learned = period != nullptr;
  // (18)-(20) use the attitude of the previous sample; the first sample has none, so it
  // primes the filters and the delay line and commands the rotors to zero.
  if (!primed_) prev_roll_pitch_rad_ = {s.att_rad[0], s.att_rad[1]};

  control::AttitudeState att;
  att.att_rad = s.att_rad;
  att.rate_radps = s.rate_radps;
  if (plan.rebase && primed_) rebase_derivatives();

  hal::enter_stage(probe_, hal::Stage::kPositionLaw);
  control::PositionLawInput in;
  const bool hold = plan.level == safety::Level::kHold || plan.level == safety::Level::kMotorStop;
  if (hold) {
    const control::HoldCommand h = hold_.update(s.vel_mps, pid_z_.integral(), plan.integrate);
    in.rx_mps2 = h.rx_mps2;
    in.ry_mps2 = h.ry_mps2;
    in.rz_mps2 = h.rz_mps2;
  } else {
    // D terms (control/pid.hpp): the reference's rate over the last period against the
    // measured velocity brought to the middle of that period, v - a Ts / 2, which is
    // (p_k - p_{k-1}) / Ts exactly for a constant acceleration (a is the accelerometer's mean
    // over the period), without differencing the noisy positions.
    const std::array<Real, 3> ref_rate = reference_rate_mps(static_cast<double>(tel_.t_s), ref);
    // The first sample has no period behind it: no D term (no kick from the initial error).
    std::array<Real, 3> e_rate{};
    for (std::size_t i = 0; i < 3 && primed_; ++i) {
      e_rate[i] = ref_rate[i] - (s.vel_mps[i] - Real(0.5) * control::kTs_s * s.acc_mps2[i]);
    }
    in.rx_mps2 = pid_x_.update(ref[0] - s.pos_m[0], e_rate[0], plan.integrate);
    in.ry_mps2 = pid_y_.update(ref[1] - s.pos_m[1], e_rate[1], plan.integrate);
    in.rz_mps2 = pid_z_.update(ref[2] - s.pos_m[2], e_rate[2], plan.integrate);
  }
  in.rz_mps2 = hand_over_mass(in.rz_mps2, est, cfg_.mass_handover && !hold && primed_);
  in.mass_est_kg = est.mass_kg;
  in.dist_x_est_mps2 = hold ? Real(0.0) : est.dist_x_mps2;
  in.dist_y_est_mps2 = hold ? Real(0.0) : est.dist_y_mps2;
  in.roll_prev_rad = prev_roll_pitch_rad_[0];
  in.pitch_prev_rad = prev_roll_pitch_rad_[1];
  const control::PositionLawOutput pos = position_law_.update(in);
  cnt_.tilt_singular += pos.tilt_singular ? 1u : 0u;
  cnt_.roll_guarded += pos.roll_guarded ? 1u : 0u;
  cnt_.pitch_guarded += pos.pitch_guarded ? 1u : 0u;

  hal::enter_stage(probe_, hal::Stage::kAttitude);
  const control::TorqueCommand tq = attitude_.update(
      {pos.roll_ref_rad, pos.pitch_ref_rad, cfg_.yaw_ref_rad}, att, plan.integrate);

  const control::ControlVector u = {pos.u1_rad2ps2, tq.u2, tq.u3, tq.u4};
  hal::enter_stage(probe_, hal::Stage::kMixer);
  control::MixerOutput mixed = control::mix(u, cfg_.vehicle);
  cnt_.saturated_rotors += mixed.saturated_rotors;
  if (!primed_) {
    mixed.omega_radps = {};
    tel_.priming = true;
    primed_ = true;
  }
  // Nothing non-finite leaves the firmware: the last good command goes out instead and the
  // failsafe holds from the next tick.
  const bool ok = finite(u, mixed.omega_radps);
  if (!ok) mixed.omega_radps = last_good_omega_radps_;
  if (plan.level == safety::Level::kMotorStop) mixed.omega_radps = {};
  last_good_omega_radps_ = mixed.omega_radps;
  prev_roll_pitch_rad_ = {s.att_rad[0], s.att_rad[1]};

  tel_.reference_m = ref;
  tel_.accel_cmd_mps2 = {in.rx_mps2, in.ry_mps2, in.rz_mps2};
  tel_.u = u;
  tel_.roll_ref_rad = pos.roll_ref_rad;
  tel_.pitch_ref_rad = pos.pitch_ref_rad;
  tel_.estimates = est;
  hal::enter_stage(probe_, hal::Stage::kEncode);
  if (send_rotor_command(mixed.omega_radps)) {
    periods_.begin(s.att_rad[0], s.att_rad[1], tel_.esc_cmd, est.mass_kg);
  } else {
    periods_.skip();
  }
  guard_.commanded(to_double(tel_.accel_cmd_mps2), to_double(attitude_.last_acc_cmd_radps2()),
                   tel_.commanded, ok);
}

void FlightTask::rebase_derivatives() noexcept {
  // After a tick this task did not observe (or predicted), nothing measured is differenced:
  // the position D terms take this sample's velocity and acceleration against the
  // trajectory's rate, none of which has memory (the law is, every tick, what the rebuilt
  // memory p - v Ts + a Ts^2 / 2 used to give after a gap). What is left is in the attitude
  // loop: its rates are not averaged with those of the tick before (docs/failsafe.md,
  // "Derivative memory").
  attitude_.rebase();
}

std::array<Real, 3> FlightTask::reference_rate_mps(double t_s,
                                                   const std::array<Real, 3>& ref_m) const noexcept {
  // The trajectory's mean velocity over the last period, (r(t) - r(t - Ts)) / Ts: noise-free
  // (the reference is a function of time) and without memory, so a gap cannot kick it.
  const double ts = static_cast<double>(control::kTs_s);
  const std::array<Real, 3> before = to_real(trajectory::reference_m(cfg_.trajectory, t_s - ts));
  std::array<Real, 3> v{};
  for (std::size_t i = 0; i < 3; ++i) v[i] = (ref_m[i] - before[i]) / control::kTs_s;
  return v;
}

Real FlightTask::hand_over_mass(Real rz_mps2, const estimation::Estimates& est, bool enabled) noexcept {
  // When the mass estimate's source changes (the trained network takes over, or a reset hands
  // back to the nominal value), the Z integrator is shifted so that (18) gives the collective
  // the previous estimate would have given; from then on it carries only what the new estimate
  // misses (control/bumpless.hpp).
  Real rz = rz_mps2;
  if (enabled && est.mass_learned != mass_learned_) {
    const math::Guarded<Real> h = control::handed_over_rz_mps2(rz_mps2, last_mass_kg_, est.mass_kg);
    if (!h.intervened) {
      pid_z_.shift_integral(h.value - rz_mps2);
      rz = h.value;
      ++cnt_.mass_handovers;
    }
  }
  mass_learned_ = est.mass_learned;
  last_mass_kg_ = est.mass_kg;
  return rz;
}

bool FlightTask::send_rotor_command(const control::RotorSpeeds& omega) noexcept {
  std::array<std::int16_t, 4> cmd{};
  for (std::size_t i = 0; i < 4; ++i) {
    const math::Guarded<std::int16_t> c =
        can::rotor_speed_to_cmd(static_cast<double>(omega[i]),
                                static_cast<double>(cfg_.vehicle.omega_max_radps));
    cmd[i] = c.value;
    if (c.intervened) ++cnt_.clipped_commands;
  }
  tel_.omega_radps = omega;
  tel_.esc_cmd = cmd;
  hal::CanFrame f;
  const can::dronecan::Status st = can::dronecan::encode_raw_command(
      cmd, cfg_.esc_priority, cfg_.node_id, esc_tid_.take(), f);
  if (st != can::dronecan::Status::kOk || port_.send(f) != hal::SendStatus::kOk) {
    ++cnt_.send_failures;
    return false;
  }
  tel_.commanded = true;
  return true;
}

void FlightTask::send_failsafe_status() noexcept {
  const safety::Failsafe& fs = guard_.failsafe();
  can::FcStatus st;
  st.level = static_cast<std::uint8_t>(fs.level());
  if (fs.logged() != 0) {
    const safety::Transition& last = fs.transition(fs.logged() - 1);
    st.reason = static_cast<std::uint8_t>(last.reason);
    st.at_tick = static_cast<std::uint16_t>(last.tick & 0xFFFFu);
  }
  st.transitions = static_cast<std::uint16_t>(fs.transitions() > 0xFFFFu ? 0xFFFFu : fs.transitions());
  const hal::CanFrame f = can::encode_fc_status(st, failsafe_counter_);
  failsafe_counter_.advance();
  if (port_.send(f) != hal::SendStatus::kOk) {
    ++cnt_.send_failures;
    return;
  }
  ++cnt_.status_frames;
}

void FlightTask::send_node_status() noexcept {
  can::dronecan::NodeStatus ns;
  ns.uptime_sec = static_cast<std::uint32_t>(static_cast<Real>(tick_) * control::kTs_s);
  ns.health = static_cast<std::uint8_t>(can::dronecan::Health::kOk);
  ns.mode = static_cast<std::uint8_t>(can::dronecan::Mode::kOperational);
  hal::CanFrame f;
  if (can::dronecan::encode_node_status(ns, cfg_.status_priority, cfg_.node_id, status_tid_.take(),
                                        f) != can::dronecan::Status::kOk ||
      port_.send(f) != hal::SendStatus::kOk) {
    ++cnt_.send_failures;
  }
}

}  // namespace windhover::app
