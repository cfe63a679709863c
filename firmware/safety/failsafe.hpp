// The failsafe state machine: what the flight task does when its inputs or its own timing go
// wrong. A pure class (no HAL, no clock): the flight task tells it, once per control tick, what
// it observed, and it answers with the degraded level to fly at. docs/failsafe.md gives the
// times and the behaviour per level.
//
// Levels only go up (latched until reset), as PX4's and ArduPilot's failsafes do not return to
// the mission on their own:
//   kNominal            tracking the trajectory; ticks without data are predicted (bounded)
//   kEstimatorFallback  tracking, with the model's nominal mass and no disturbance estimate
//   kHold               level attitude, horizontal velocity damped, controlled descent
//   kMotorStop          rotors commanded to zero
//
// Triggers (limits in FailsafeLimits, ticks of Ts = 10 ms):
//   sensor data unusable (missing, stale, out of sequence, bad CRC, frozen) for longer than
//     sensor_timeout_ticks                          -> kHold, reason = the dominant cause
//   in kHold, sensor data unusable for hold_blind_ticks more -> kMotorStop
//   estimator networks reset estimator_resets times within estimator_window_ticks, or a
//     non-finite estimate                           -> kEstimatorFallback
//   overrun_limit deadline overruns within overrun_window_ticks -> kEstimatorFallback
//     (the learning is the expensive part of a tick: shed it)
//   a non-finite control output                     -> kHold
//   the onboard EKF degraded (a sensor lost or refused, its estimate still usable) -> kHold
//     at once (the filter's own flags already wait: 2 s without position, 10 rejections)
//   roll or pitch beyond tilt_limit_rad for longer than tilt_ticks (the vehicle has lost
//     attitude control: flipped, or a loop gone unstable, e.g. on sensor data delayed by two
//     ticks or more, which no counter shows) -> kMotorStop (flight termination, as PX4's
//     attitude failure detector does; docs/failsafe.md says why 80 degrees, not PX4's 60)
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace windhover::safety {

enum class Level : std::uint8_t { kNominal = 0, kEstimatorFallback = 1, kHold = 2, kMotorStop = 3 };

enum class Reason : std::uint8_t {
  kNone = 0,
  kSensorMissing = 1,    ///< no complete snapshot (frames lost)
  kSensorStale = 2,      ///< frames repeat their alive counter (sender stuck)
  kSensorSequence = 3,   ///< alive counter jumps beyond the accepted step
  kSensorCrc = 4,        ///< frames fail their CRC
  kSensorFrozen = 5,     ///< complete snapshots whose values do not change
  kEstimatorDivergence = 6,
  kDeadlineOverrun = 7,
  kNonFiniteControl = 8,
  kAttitudeFailure = 9,  ///< roll or pitch beyond the limit for longer than its time
  kNavDegraded = 10,     ///< the onboard EKF lost or refuses a sensor (its estimate still holds)
};
inline constexpr std::uint8_t kReasonCount = 11;

std::string_view name(Level level) noexcept;
std::string_view name(Reason reason) noexcept;

struct FailsafeLimits {
  std::uint32_t sensor_timeout_ticks = 25;    ///< 250 ms of unusable sensor data -> hold
  std::uint32_t hold_blind_ticks = 100;       ///< 1 s more without usable data in hold -> stop
  std::uint32_t estimator_resets = 3;         ///< network resets ...
  std::uint32_t estimator_window_ticks = 200; ///< ... within 2 s -> estimator fallback
  std::uint32_t overrun_limit = 5;            ///< deadline overruns ...
  std::uint32_t overrun_window_ticks = 100;   ///< ... within 1 s -> estimator fallback
  double tilt_limit_rad = 1.3962634015954636; ///< |roll| or |pitch| beyond 80 deg ...
  std::uint32_t tilt_ticks = 30;              ///< ... for more than 300 ms -> motors stop
};

/// What the flight task saw in one control tick.
struct TickObservation {
  /// Why the tick had no usable snapshot (kNone: it had one). One of the kSensor* reasons.
  Reason sensor_fault = Reason::kNone;
  std::uint32_t estimator_resets_total = 0;  ///< cumulative network resets of the bank
  bool estimates_finite = true;
  std::uint32_t overruns_total = 0;          ///< cumulative deadline overruns reported
  bool control_finite = true;                ///< the control output of the previous tick
  double tilt_rad = -1.0;                    ///< max(|roll|, |pitch|) of the snapshot flown; < 0: none
  /// The onboard EKF (real sensors) flies on a degraded estimate: a position source lost or a
  /// sensor refused by its gate (app::NavInput::degraded()).
  bool nav_degraded = false;
};

struct Transition {
  std::uint64_t tick = 0;
  Level from = Level::kNominal;
  Level to = Level::kNominal;
  Reason reason = Reason::kNone;
};

class Failsafe {
 public:
  static constexpr std::size_t kLogCapacity = 16;  ///< transitions kept; later ones only counted

  constexpr Failsafe() noexcept = default;
  explicit constexpr Failsafe(const FailsafeLimits& limits) noexcept : lim_(limits) {}

  /// One control tick; returns the level to fly this tick at.
  Level update(std::uint64_t tick, const TickObservation& obs) noexcept;

  [[nodiscard]] Level level() const noexcept { return level_; }
  /// The estimators are not to be trusted (divergence or overruns), whatever the level.
  [[nodiscard]] bool nominal_estimates() const noexcept { return nominal_estimates_; }
  [[nodiscard]] bool engaged() const noexcept { return transitions_ != 0; }
  /// Transitions made (all, including those beyond the log's capacity).
  [[nodiscard]] std::uint32_t transitions() const noexcept { return transitions_; }
  [[nodiscard]] std::size_t logged() const noexcept {
    return transitions_ < kLogCapacity ? transitions_ : kLogCapacity;
  }
  [[nodiscard]] const Transition& transition(std::size_t i) const noexcept { return log_[i]; }
  /// Consecutive ticks without usable sensor data (0 on a tick with data).
  [[nodiscard]] std::uint32_t sensor_gap_ticks() const noexcept { return gap_ticks_; }
  /// Ticks that ended a sensor gap of each reason (for counters), indexed by Reason.
  [[nodiscard]] const std::array<std::uint32_t, kReasonCount>& unusable_ticks() const noexcept {
    return unusable_;
  }
  [[nodiscard]] const FailsafeLimits& limits() const noexcept { return lim_; }

 private:
  void raise(std::uint64_t tick, Level to, Reason why) noexcept;
  /// True when `count` events happened within `window` ticks, by the ring of recent event ticks.
  template <std::size_t N>
  static bool burst(std::array<std::uint64_t, N>& ring, std::uint32_t& seen, std::uint32_t total,
                    std::uint32_t limit, std::uint32_t window, std::uint64_t tick) noexcept;
  Reason dominant_gap_reason() const noexcept;

  FailsafeLimits lim_{};
  Level level_ = Level::kNominal;
  bool nominal_estimates_ = false;
  std::uint32_t transitions_ = 0;
  std::array<Transition, kLogCapacity> log_{};
  std::uint32_t gap_ticks_ = 0;
  std::uint32_t blind_in_hold_ = 0;
  std::uint32_t tilted_ticks_ = 0;  ///< consecutive ticks beyond the tilt limit
  std::array<std::uint32_t, kReasonCount> gap_reasons_{};  ///< per reason, in the current gap
  std::array<std::uint32_t, kReasonCount> unusable_{};     ///< per reason, whole flight
  static constexpr std::size_t kRing = 8;
  std::array<std::uint64_t, kRing> reset_ticks_{};
  std::uint32_t resets_seen_ = 0;
  std::array<std::uint64_t, kRing> overrun_ticks_{};
  std::uint32_t overruns_seen_ = 0;
};

}  // namespace windhover::safety
