#include "firmware/safety/tick_guard.hpp"

#include <cmath>

namespace windhover::safety {
namespace {

bool same_values(const can::SensorSample& a, const can::SensorSample& b) noexcept {
  return a.pos_m == b.pos_m && a.vel_mps == b.vel_mps && a.acc_mps2 == b.acc_mps2 &&
         a.att_rad == b.att_rad && a.rate_radps == b.rate_radps;
}

/// How far the sample index moved from `from` to `to`, modulo 2^24.
std::uint32_t tick_advance(std::uint32_t from, std::uint32_t to) noexcept {
  return (to - from) % can::kTickModulus;
}

/// The frames a period's learning sample measures at its end (mean acceleration over it, the
/// attitude), and at its start (the attitude), as fresh_frames bits of 0x100 + i.
constexpr std::uint8_t kFrameAccXy = 1u << 3;
constexpr std::uint8_t kFrameAccZYaw = 1u << 4;
constexpr std::uint8_t kFrameAttRp = 1u << 5;
constexpr std::uint8_t kPeriodEndFrames = kFrameAccXy | kFrameAccZYaw | kFrameAttRp;

bool measured(const can::SensorSample& s, std::uint8_t frames) noexcept {
  return (s.fresh_frames & frames) == frames;
}

}  // namespace

Reason TickGuard::classify(const can::RxCounters& rx) const noexcept {
  if (rx.bad_crc != last_rx_.bad_crc) return Reason::kSensorCrc;
  if (rx.wrong_sequence != last_rx_.wrong_sequence) return Reason::kSensorSequence;
  if (rx.repeated != last_rx_.repeated) return Reason::kSensorStale;
  return Reason::kSensorMissing;
}

void TickGuard::predict(can::SensorSample& s, std::uint32_t ticks) const noexcept {
  const double dt = ts_s_;
  if (ticks > 0) s.fresh_frames = 0;  // nothing of a predicted state is measured
  for (std::uint32_t n = 0; n < ticks; ++n) {
    for (std::size_t i = 0; i < 3; ++i) {
      const double a = accel_cmd_[i] + accel_offset_[i];
      s.pos_m[i] += s.vel_mps[i] * dt + 0.5 * a * dt * dt;
      s.vel_mps[i] += a * dt;
      s.acc_mps2[i] = a;
      const double alpha = ang_acc_cmd_[i];
      s.att_rad[i] += s.rate_radps[i] * dt + 0.5 * alpha * dt * dt;
      s.rate_radps[i] += alpha * dt;
    }
    s.tick = (s.tick + 1u) % can::kTickModulus;
  }
}

TickPlan TickGuard::plan(std::uint64_t tick, const can::SensorSample* snapshot,
                         const can::RxCounters& rx, const TickObservation& health) noexcept {
  TickPlan p;
  Reason fault = Reason::kNone;
  std::uint32_t late_by = 0;
  bool usable = snapshot != nullptr;
  if (usable && have_observed_ && same_values(*snapshot, observed_)) {
    usable = false;  // complete, but nothing new in it
    fault = Reason::kSensorFrozen;
    ++cnt_.frozen_snapshots;
  }
  if (usable && have_observed_) {
    const std::uint64_t elapsed = tick - observed_at_;
    const std::uint32_t advance = tick_advance(observed_.tick, snapshot->tick);
    if (advance < elapsed) late_by = static_cast<std::uint32_t>(elapsed - advance);
    if (late_by > failsafe_.limits().sensor_timeout_ticks) {
      usable = false;  // too old to predict from
      fault = Reason::kSensorMissing;
    }
  }
  if (!usable && fault == Reason::kNone) fault = classify(rx);
  last_rx_ = rx;

  TickObservation obs = health;
  obs.sensor_fault = have_state_ || usable ? fault : Reason::kNone;  // no data yet is no fault
  obs.control_finite = last_finite_;
  if (usable) {
    const double roll = snapshot->att_rad[0] < 0 ? -snapshot->att_rad[0] : snapshot->att_rad[0];
    const double pitch = snapshot->att_rad[1] < 0 ? -snapshot->att_rad[1] : snapshot->att_rad[1];
    obs.tilt_rad = roll > pitch || roll != roll ? roll : pitch;
  }
  const std::uint32_t before = failsafe_.transitions();
  p.level = failsafe_.update(tick, obs);
  p.level_changed = failsafe_.transitions() != before;

  if (usable) {
    const bool consecutive = have_observed_ && tick == observed_at_ + 1 &&
                             tick_advance(observed_.tick, snapshot->tick) == 1;
    // A learning sample is the period [t-1, t]: the command applied over it (sent at t-1), the
    // attitude measured at t-1 (start) and the acceleration and attitude measured at t (end).
    // Whether the command came from measured or held values does not matter to the sample; a
    // value the receiver held or the guard predicted never enters it.
    p.learn = late_by == 0 && consecutive && last_att_measured_ && last_tick_sent_ &&
              measured(*snapshot, kPeriodEndFrames);
    p.rebase = !(late_by == 0 && consecutive && last_tick_fresh_);
    // The disturbance the observed period showed, if it was commanded from observed data.
    if (consecutive && last_tick_fresh_ && last_tick_sent_ &&
        measured(*snapshot, kFrameAccXy | kFrameAccZYaw)) {
      for (std::size_t i = 0; i < 3; ++i) accel_offset_[i] = snapshot->acc_mps2[i] - accel_cmd_[i];
    }
    observed_ = *snapshot;
    observed_at_ = tick;
    have_observed_ = true;
    state_ = *snapshot;
    if (late_by != 0) predict(state_, late_by);
    have_state_ = true;
    p.source = late_by == 0 ? Source::kFresh : Source::kLate;
    p.integrate = late_by == 0;
  } else if (have_state_) {
    predict(state_, 1);
    p.source = Source::kPredicted;
    p.rebase = true;
  }
  p.sample = state_;
  switch (p.source) {
    case Source::kFresh: ++cnt_.fresh_ticks; break;
    case Source::kLate: ++cnt_.late_ticks; break;
    case Source::kPredicted: ++cnt_.predicted_ticks; break;
    case Source::kNone: break;
  }
  last_tick_fresh_ = p.source == Source::kFresh;
  last_att_measured_ = last_tick_fresh_ && measured(p.sample, kFrameAttRp);
  last_tick_sent_ = false;
  return p;
}

void TickGuard::commanded(const std::array<double, 3>& accel_mps2,
                          const std::array<double, 3>& ang_acc_radps2, bool sent,
                          bool finite) noexcept {
  last_finite_ = finite;
  if (!finite) {
    ++cnt_.non_finite_outputs;
  } else {
    accel_cmd_ = accel_mps2;
    ang_acc_cmd_ = ang_acc_radps2;
  }
  last_tick_sent_ = sent;
}

}  // namespace windhover::safety
