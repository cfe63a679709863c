// The flight task: the thin runtime that wires the control algorithms to the CAN port.
//
// Once per control period (Ts = 10 ms) step() drains the port, and when a complete sensor
// snapshot has arrived runs the cascade
//   outer PIDs -> position laws (18)-(20) -> attitude PIDs + (10)-(12) compensation -> mixer
// and sends one DroneCAN RawCommand; then the neural estimators learn the period that ended
// (their online iterations and offline training units run after the command has gone out, so
// they add to the period's work, not to the command's latency). No allocation, no exceptions,
// no OS calls.
//
// Two entry points (docs/timing.md, "Pre-emptible learning"): control_part() is everything the
// command depends on (decode, the estimates' forward passes, the laws, the mixer, encode,
// send); learning_part() is what comes after it (the neural estimators' online LM iterations
// and offline units, the EKF's update). The control part of tick k hands the learning the
// period's data in a fixed-size PeriodJob through a queue of kLearningQueueDepth jobs;
// step() is control_part() then learning_part(), each period's learning with its full counted
// budget before the next control, as every lockstep caller (sim, fc, replay, PIL, wcet) runs.
//
// Synchronisation, for a learning part that runs in the background (the image's main loop)
// and is pre-empted by the control part (its timer interrupt), on one core:
// - the control part never reads what the learning writes half-way: the networks' forward
//   passes use the weights the learning last published with one index store
//   (estimation/neural_estimator.hpp), the period's data travel by value in the job;
// - the control part never waits for the learning: when the learning of an earlier period is
//   still running or queued at a tick's start, counters().learning_behind counts the tick;
//   when the queue is full, the period's job is dropped and counters().learning_dropped counts
//   it. Either way the command goes out on time, from the last published weights;
// - the control part is never pre-empted by the learning, and learning_part() must not be
//   called from two contexts. With set_background_learning(true) the EKF's update moves to the
//   end of the control part (after the command), since its input arrives there.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/app/flight_config.hpp"
#include "firmware/app/flight_telemetry.hpp"
#include "firmware/app/learning_queue.hpp"
#include "firmware/app/nav_input.hpp"
#include "firmware/app/period_recorder.hpp"
#include "firmware/can/dronecan.hpp"
#include "firmware/can/sensor_frames.hpp"
#include "firmware/control/attitude_controller.hpp"
#include "firmware/control/hold_descent.hpp"
#include "firmware/control/mixer.hpp"
#include "firmware/control/pid.hpp"
#include "firmware/control/position_law.hpp"
#include "firmware/control/vehicle.hpp"
#include "firmware/estimation/estimator_slot.hpp"
#include "firmware/safety/tick_guard.hpp"
#include "firmware/trajectory/trajectory.hpp"
#include "hal/can_port.hpp"
#include "hal/stage_probe.hpp"

namespace windhover::app {

class FlightTask {
 public:
  FlightTask(const FlightConfig& config, hal::CanPort& port) noexcept;

  /// What the learning of one period needs, captured by the control part of its tick.
  struct PeriodJob {
    estimation::LearningJob estimator{};  ///< the neural estimators' period (or held tick)
    bool offline_on_hold = true;  ///< false above nominal: the failsafe has stopped the learning
    bool nav_update = true;       ///< the EKF's update is this job's (not the control part's)
  };
  /// The hand-off's depth: the periods that may wait for the learning, the one being learnt
  /// included.
  static constexpr std::size_t kLearningQueueDepth = 2;

  /// One control period: control_part(), then learning_part(). Call at the fixed rate 1 / Ts.
  void step() noexcept;
  /// The control part of one period (the command goes out); queues the period's learning.
  void control_part() noexcept;
  /// The learning part: the oldest queued period, with its full counted budget; false if no
  /// period was waiting.
  bool learning_part() noexcept;
  /// The learning runs in another context than the control part (the image's timer mode):
  /// the EKF's update stays in the control part. Set before the first tick.
  void set_background_learning(bool on) noexcept { background_learning_ = on; }
  /// Periods waiting for the learning, the one being learnt included (it keeps its slot).
  [[nodiscard]] std::size_t learning_queued() const noexcept { return learning_.size(); }

  [[nodiscard]] const FlightTelemetry& telemetry() const noexcept { return tel_; }
  [[nodiscard]] const FlightCounters& counters() const noexcept { return cnt_; }
  [[nodiscard]] const can::SensorReceiver& sensor_receiver() const noexcept { return sensors_; }
  /// Real sensors through the onboard EKF (FlightConfig::nav; disabled on ideal sensors).
  [[nodiscard]] const NavInput& nav() const noexcept { return nav_; }
  [[nodiscard]] const estimation::EstimatorSlot& estimator() const noexcept { return estimator_; }
  [[nodiscard]] estimation::EstimatorSlot& estimator() noexcept { return estimator_; }
  /// The failsafe and what each tick controlled from.
  [[nodiscard]] const safety::TickGuard& guard() const noexcept { return guard_; }
  /// The runtime reports a missed control deadline (counted by the failsafe).
  void note_deadline_overrun() noexcept { guard_.note_overrun(); }
  /// Timing hook (windhover-wcet): the probe sees every stage boundary; null (the default)
  /// turns it off. The probe must outlive the task or be reset to null.
  void set_stage_probe(hal::StageProbe* probe) noexcept {
    probe_ = probe;
    estimator_.bank().set_stage_probe(probe);
    nav_.set_stage_probe(probe);
  }

 private:
  void drain_port() noexcept;
  void control(const safety::TickPlan& plan) noexcept;
  /// After a tick without (or with predicted) data: the attitude setpoints' derivative is
  /// primed again (control/bumpless.hpp); the measured rates in the D terms need no memory.
  void rebase_derivatives() noexcept;
  /// The trajectory's rate over the period ending at t_s [m/s] (ref_m: the reference at t_s),
  /// the reference part of the position D terms.
  [[nodiscard]] std::array<Real, 3> reference_rate_mps(double t_s,
                                                       const std::array<Real, 3>& ref_m) const noexcept;
  /// The Z command after the mass hand-over (enabled: FlightConfig::mass_handover, flying the
  /// cascade, primed); tracks the mass estimate's source either way.
  Real hand_over_mass(Real rz_mps2, const estimation::Estimates& est, bool enabled) noexcept;
  /// true when the command went out.
  bool send_rotor_command(const control::RotorSpeeds& omega) noexcept;
  void send_node_status() noexcept;
  void send_failsafe_status() noexcept;

  FlightConfig cfg_;
  hal::CanPort& port_;
  can::SensorReceiver sensors_;
  can::TruthReceiver truth_;
  NavInput nav_;
  estimation::EstimatorSlot estimator_;
  safety::TickGuard guard_;
  control::Pid pid_x_, pid_y_, pid_z_;
  control::PositionLaw position_law_;
  control::AttitudeController attitude_;
  control::HoldDescent hold_;  ///< the failsafe's controlled descent (hold, motor stop)
  can::dronecan::TransferId esc_tid_{};
  can::dronecan::TransferId status_tid_{};
  can::AliveCounter failsafe_counter_{};
  control::RotorSpeeds last_good_omega_radps_{};
  std::array<Real, 2> prev_roll_pitch_rad_{};
  bool primed_ = false;
  bool mass_learned_ = false;   ///< last sample's mass estimate came from the network
  Real last_mass_kg_ = 0.0;     ///< the mass estimate the last sample used
  /// What the estimators learn from: the period that started at the last command.
  PeriodRecorder periods_;
  std::uint64_t tick_ = 0;
  FlightTelemetry tel_{};
  FlightCounters cnt_{};
  hal::StageProbe* probe_ = nullptr;
  LearningQueue<PeriodJob, kLearningQueueDepth> learning_{};
  bool background_learning_ = false;
};

// The hand-off carries a period's data (PeriodData, the networks' three inputs), never weights.
static_assert(sizeof(FlightTask::PeriodJob) <= 256, "a period's learning job stays small");

}  // namespace windhover::app
