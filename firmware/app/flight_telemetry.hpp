// What the flight task reports (FlightTask::telemetry(), counters()), apart from the task:
// logs and summaries read these without reaching the estimators' headers (and Eigen).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/control/mixer.hpp"
#include "firmware/estimation/estimates.hpp"
#include "firmware/math/real.hpp"
#include "firmware/safety/failsafe.hpp"
#include "firmware/safety/tick_guard.hpp"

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
  /// Ticks whose control part began while the learning of an earlier period was still running
  /// or queued (FlightTask::learning_part() in the background; 0 in lockstep).
  std::uint64_t learning_behind = 0;
  /// Periods whose learning was dropped: the hand-off queue was full (never a late command).
  std::uint64_t learning_dropped = 0;
};

}  // namespace windhover::app
