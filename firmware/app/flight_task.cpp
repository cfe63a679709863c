#include "firmware/app/flight_task.hpp"

#include "firmware/can/esc_scaling.hpp"

namespace windhover::app {

namespace {
estimation::BankConfig bank_config(const FlightConfig& c) noexcept {
  estimation::BankConfig b = c.estimators;
  b.nominal_mass_kg = c.vehicle.mass_kg;
  b.thrust_coeff = c.vehicle.thrust_coeff_Ns2;
  b.gravity_mps2 = control::kGravity_mps2;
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
}  // namespace

FlightTask::FlightTask(const FlightConfig& config, hal::CanPort& port) noexcept
    : cfg_(config),
      port_(port),
      estimator_(config.estimator, bank_config(config), dob_config(config)),
      pid_x_(config.gains.x, control::kTs_s),
      pid_y_(config.gains.y, control::kTs_s),
      pid_z_(config.gains.z, control::kTs_s),
      position_law_(config.vehicle),
      attitude_(config.vehicle, config.gains, control::kTs_s) {}

void FlightTask::drain_port() noexcept {
  hal::ReceivedFrame rf;
  while (port_.receive(rf)) {
    can::RxStatus st = sensors_.on_frame(rf.frame);
    if (st == can::RxStatus::kUnknownId) st = truth_.on_frame(rf.frame);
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
  hal::enter_stage(probe_, hal::Stage::kDecode);
  drain_port();
  tel_.tick = tick_;
  tel_.t_s = static_cast<Real>(tick_) * control::kTs_s;
  tel_.commanded = false;
  tel_.priming = false;

  can::SensorSample sample;
  if (sensors_.take(sample)) {
    ++cnt_.snapshots;
    control(sample);
  } else {
    ++cnt_.missed_snapshots;  // no command: the ESCs time out if this persists
    commanded_last_tick_ = false;
  }
  hal::enter_stage(probe_, hal::Stage::kEncode);
  if (cfg_.status_every_ticks != 0 && tick_ % cfg_.status_every_ticks == 0) send_node_status();
  ++tick_;
  if (probe_ != nullptr) probe_->end_tick();
}

void FlightTask::control(const can::SensorSample& sample) noexcept {
  const struct {
    std::array<Real, 3> pos_m, acc_mps2, att_rad, rate_radps;
  } s{to_real(sample.pos_m), to_real(sample.acc_mps2), to_real(sample.att_rad),
      to_real(sample.rate_radps)};
  const std::array<Real, 3> ref =
      to_real(trajectory::reference_m(cfg_.trajectory, static_cast<double>(tel_.t_s)));
  // The period [t_{i-1}, t_i] that just ended, if this task commanded it.
  estimation::PeriodData period;
  const bool have_period = commanded_last_tick_;
  if (have_period) {
    period.acc_mps2[0] = s.acc_mps2[0];
    period.acc_mps2[1] = s.acc_mps2[1];
    period.acc_mps2[2] = s.acc_mps2[2];
    period.roll_start_rad = prev_roll_pitch_rad_[0];
    period.pitch_start_rad = prev_roll_pitch_rad_[1];
    period.roll_end_rad = s.att_rad[0];
    period.pitch_end_rad = s.att_rad[1];
    period.u1_rad2ps2 = last_u1_sent_rad2ps2_;
    period.mass_est_kg = last_mass_est_kg_;
  }
  const estimation::Estimates est = estimator_.current(have_period ? &period : nullptr);
  tel_.learned = have_period;
  last_mass_est_kg_ = est.mass_kg;
  // (18)-(20) use the attitude of the previous sample; the first sample has none, so it
  // primes the filters and the delay line and commands the rotors to zero.
  if (!primed_) prev_roll_pitch_rad_ = {s.att_rad[0], s.att_rad[1]};

  hal::enter_stage(probe_, hal::Stage::kPositionLaw);
  control::PositionLawInput in;
  in.rx_mps2 = pid_x_.update(ref[0] - s.pos_m[0]);
  in.ry_mps2 = pid_y_.update(ref[1] - s.pos_m[1]);
  in.rz_mps2 = pid_z_.update(ref[2] - s.pos_m[2]);
  in.mass_est_kg = est.mass_kg;
  in.dist_x_est_mps2 = est.dist_x_mps2;
  in.dist_y_est_mps2 = est.dist_y_mps2;
  in.roll_prev_rad = prev_roll_pitch_rad_[0];
  in.pitch_prev_rad = prev_roll_pitch_rad_[1];
  const control::PositionLawOutput pos = position_law_.update(in);
  cnt_.tilt_singular += pos.tilt_singular ? 1u : 0u;
  cnt_.roll_guarded += pos.roll_guarded ? 1u : 0u;
  cnt_.pitch_guarded += pos.pitch_guarded ? 1u : 0u;

  hal::enter_stage(probe_, hal::Stage::kAttitude);
  control::AttitudeState att;
  att.att_rad = s.att_rad;
  att.rate_radps = s.rate_radps;
  const control::TorqueCommand tq =
      attitude_.update({pos.roll_ref_rad, pos.pitch_ref_rad, cfg_.yaw_ref_rad}, att);

  const control::ControlVector u = {pos.u1_rad2ps2, tq.u2, tq.u3, tq.u4};
  hal::enter_stage(probe_, hal::Stage::kMixer);
  control::MixerOutput mixed = control::mix(u, cfg_.vehicle);
  cnt_.saturated_rotors += mixed.saturated_rotors;
  if (!primed_) {
    mixed.omega_radps = {};
    tel_.priming = true;
    primed_ = true;
  }
  prev_roll_pitch_rad_ = {s.att_rad[0], s.att_rad[1]};

  tel_.reference_m = ref;
  tel_.accel_cmd_mps2 = {in.rx_mps2, in.ry_mps2, in.rz_mps2};
  tel_.u = u;
  tel_.roll_ref_rad = pos.roll_ref_rad;
  tel_.pitch_ref_rad = pos.pitch_ref_rad;
  tel_.estimates = est;
  hal::enter_stage(probe_, hal::Stage::kEncode);
  send_rotor_command(mixed.omega_radps);
}

void FlightTask::send_rotor_command(const control::RotorSpeeds& omega) noexcept {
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
  control::RotorSpeeds sent{};
  for (std::size_t i = 0; i < 4; ++i) {
    sent[i] = static_cast<Real>(
        can::cmd_to_rotor_speed(cmd[i], static_cast<double>(cfg_.vehicle.omega_max_radps)));
  }
  last_u1_sent_rad2ps2_ = control::control_from_rotor_speeds(sent)[0];
  commanded_last_tick_ = false;
  hal::CanFrame f;
  const can::dronecan::Status st = can::dronecan::encode_raw_command(
      cmd, cfg_.esc_priority, cfg_.node_id, esc_tid_.take(), f);
  if (st != can::dronecan::Status::kOk || port_.send(f) != hal::SendStatus::kOk) {
    ++cnt_.send_failures;
    return;
  }
  tel_.commanded = true;
  commanded_last_tick_ = true;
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
