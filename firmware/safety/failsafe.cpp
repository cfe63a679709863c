#include "firmware/safety/failsafe.hpp"

namespace windhover::safety {

std::string_view name(Level level) noexcept {
  switch (level) {
    case Level::kNominal: return "nominal";
    case Level::kEstimatorFallback: return "estimator_fallback";
    case Level::kHold: return "hold";
    case Level::kMotorStop: return "motor_stop";
  }
  return "unknown";
}

std::string_view name(Reason reason) noexcept {
  switch (reason) {
    case Reason::kNone: return "none";
    case Reason::kSensorMissing: return "sensor_missing";
    case Reason::kSensorStale: return "sensor_stale";
    case Reason::kSensorSequence: return "sensor_sequence";
    case Reason::kSensorCrc: return "sensor_crc";
    case Reason::kSensorFrozen: return "sensor_frozen";
    case Reason::kEstimatorDivergence: return "estimator_divergence";
    case Reason::kDeadlineOverrun: return "deadline_overrun";
    case Reason::kNonFiniteControl: return "non_finite_control";
    case Reason::kAttitudeFailure: return "attitude_failure";
    case Reason::kNavDegraded: return "nav_degraded";
  }
  return "unknown";
}

void Failsafe::raise(std::uint64_t tick, Level to, Reason why) noexcept {
  if (static_cast<std::uint8_t>(to) <= static_cast<std::uint8_t>(level_)) return;
  if (transitions_ < kLogCapacity) log_[transitions_] = {tick, level_, to, why};
  if (transitions_ != UINT32_MAX) ++transitions_;
  level_ = to;
}

template <std::size_t N>
bool Failsafe::burst(std::array<std::uint64_t, N>& ring, std::uint32_t& seen, std::uint32_t total,
                     std::uint32_t limit, std::uint32_t window, std::uint64_t tick) noexcept {
  static_assert(N > 0);
  bool hit = false;
  // Every new event is stamped with this tick; the limit-th most recent one decides.
  while (seen < total) {
    ring[seen % N] = tick;
    ++seen;
    if (limit == 0 || limit > N) continue;
    if (seen >= limit) {
      const std::uint64_t oldest = ring[(seen - limit) % N];
      if (tick - oldest < window) hit = true;
    }
  }
  return hit;
}

Reason Failsafe::dominant_gap_reason() const noexcept {
  Reason best = Reason::kSensorMissing;
  std::uint32_t most = 0;
  for (std::uint8_t r = static_cast<std::uint8_t>(Reason::kSensorMissing);
       r <= static_cast<std::uint8_t>(Reason::kSensorFrozen); ++r) {
    if (gap_reasons_[r] > most) {
      most = gap_reasons_[r];
      best = static_cast<Reason>(r);
    }
  }
  return best;
}

Level Failsafe::update(std::uint64_t tick, const TickObservation& obs) noexcept {
  const auto sf = static_cast<std::uint8_t>(obs.sensor_fault);
  const bool usable = obs.sensor_fault == Reason::kNone ||
                      sf > static_cast<std::uint8_t>(Reason::kSensorFrozen);
  if (usable) {
    gap_ticks_ = 0;
    gap_reasons_ = {};
    blind_in_hold_ = 0;
  } else {
    if (gap_ticks_ != UINT32_MAX) ++gap_ticks_;
    ++gap_reasons_[sf];
    ++unusable_[sf];
    if (gap_ticks_ > lim_.sensor_timeout_ticks) raise(tick, Level::kHold, dominant_gap_reason());
    if (level_ == Level::kHold) {
      ++blind_in_hold_;
      if (blind_in_hold_ > lim_.hold_blind_ticks) raise(tick, Level::kMotorStop, dominant_gap_reason());
    }
  }
  if (!obs.control_finite) raise(tick, Level::kHold, Reason::kNonFiniteControl);
  if (obs.nav_degraded) raise(tick, Level::kHold, Reason::kNavDegraded);
  // A tick without a snapshot leaves the count as it is; a tilt that is not a number is beyond
  // every limit.
  if (obs.tilt_rad < 0.0) {
  } else if (!(obs.tilt_rad <= lim_.tilt_limit_rad)) {
    if (tilted_ticks_ != UINT32_MAX) ++tilted_ticks_;
    if (tilted_ticks_ > lim_.tilt_ticks) raise(tick, Level::kMotorStop, Reason::kAttitudeFailure);
  } else {
    tilted_ticks_ = 0;
  }
  const bool resets = burst(reset_ticks_, resets_seen_, obs.estimator_resets_total,
                            lim_.estimator_resets, lim_.estimator_window_ticks, tick);
  if (resets || !obs.estimates_finite) {
    nominal_estimates_ = true;
    raise(tick, Level::kEstimatorFallback, Reason::kEstimatorDivergence);
  }
  if (burst(overrun_ticks_, overruns_seen_, obs.overruns_total, lim_.overrun_limit,
            lim_.overrun_window_ticks, tick)) {
    nominal_estimates_ = true;
    raise(tick, Level::kEstimatorFallback, Reason::kDeadlineOverrun);
  }
  return level_;
}

}  // namespace windhover::safety
