// The flight task: the thin runtime that wires the control algorithms to the CAN port.
//
// Once per control period (Ts = 10 ms) step() drains the port, and when a complete sensor
// snapshot has arrived runs the cascade
//   outer PIDs -> position laws (18)-(20) -> attitude PIDs + (10)-(12) compensation -> mixer
// and sends one DroneCAN RawCommand; then the neural estimators learn the period that ended
// (their online iterations and offline training units run after the command has gone out, so
// they add to the period's work, not to the command's latency). No allocation, no exceptions,
// no OS calls.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/app/flight_config.hpp"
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

/// What the task computed in its last control sample (for logs and tests).
struct FlightTelemetry {
  std::uint64_t tick = 0;
  Real t_s = 0.0;
  bool commanded = false;  ///< a RawCommand was sent this tick
  bool priming = false;    ///< first sample: filters primed, rotors commanded to zero
  std::array<Real, 3> reference_m{};
  std::array<Real, 3> accel_cmd_mps2{};  ///< rX, rY, rZ
  control::ControlVector u{};
  Real roll_ref_rad = 0.0;
  Real pitch_ref_rad = 0.0;
  control::RotorSpeeds omega_radps{};
  std::array<std::int16_t, 4> esc_cmd{};
  estimation::Estimates estimates{};
  bool learned = false;  ///< the estimators were given the data of the last period
  safety::Source source = safety::Source::kNone;  ///< what the tick controlled from
  safety::Level level = safety::Level::kNominal;  ///< failsafe level flown this tick
};

struct FlightCounters {
  std::uint64_t snapshots = 0;         ///< complete sensor snapshots used
  std::uint64_t missed_snapshots = 0;  ///< ticks without a new snapshot (no command sent)
  std::uint64_t rejected_frames = 0;   ///< sensor/truth frames the E2E receivers refused
  std::uint64_t foreign_frames = 0;    ///< frames not addressed to the flight task
  std::uint64_t tilt_singular = 0;     ///< (18) singular branch taken
  std::uint64_t roll_guarded = 0;      ///< (19) guard: thrust zero or asin clamped
  std::uint64_t pitch_guarded = 0;     ///< (20) guard
  std::uint64_t saturated_rotors = 0;  ///< rotor-samples at a speed limit
  std::uint64_t clipped_commands = 0;  ///< ESC command values that had to be clipped
  std::uint64_t send_failures = 0;
  std::uint64_t mass_handovers = 0;    ///< Z integrator handed over (mass estimate's source changed)
  std::uint64_t status_frames = 0;     ///< failsafe status frames (0x120) sent
};

class FlightTask {
 public:
  FlightTask(const FlightConfig& config, hal::CanPort& port) noexcept;

  /// One control period. Call at the fixed rate 1 / Ts.
  void step() noexcept;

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
  }

 private:
  void drain_port() noexcept;
  void control(const safety::TickPlan& plan) noexcept;
  /// After a tick without (or with predicted) data: the PIDs' and the attitude loop's
  /// derivative memory rebuilt from this sample (control/bumpless.hpp).
  void rebase_derivatives(const std::array<Real, 3>& pos_m, const std::array<Real, 3>& vel_mps,
                          const std::array<Real, 3>& acc_mps2,
                          const control::AttitudeState& att) noexcept;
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
};

}  // namespace windhover::app
