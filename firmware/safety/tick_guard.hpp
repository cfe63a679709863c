// What a control tick works from, decided before the control laws run (docs/failsafe.md):
//
// - fresh: the snapshot of this tick arrived (its sample tick advanced as far as the task's
//   ticks did) and its values changed: used as is (signals of frames lost from it carried one
//   period by the receiver's hold rule); the estimators may learn from the period that just
//   ended if its acceleration and attitude frames came now, the previous tick's attitude frame
//   came then, and the previous tick's command was sent.
// - late: a snapshot arrived but describes an earlier tick (it advanced less than the task's
//   ticks did): its state is predicted forward by the ticks it is late.
// - predicted: no usable snapshot (missing, stale, out of sequence, bad CRC, or frozen values):
//   the state is predicted from the last one, with the commanded accelerations (translation:
//   the last command plus the disturbance the last observed period showed; rotation: the
//   attitude loop's angular acceleration command).
// Late and predicted ticks hold the PID integrators and never feed the estimators: they learn
// only from periods they observed. The failsafe (failsafe.hpp) bounds how long this lasts.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/can/sensor_frames.hpp"
#include "firmware/safety/failsafe.hpp"

namespace windhover::safety {

enum class Source : std::uint8_t {
  kNone,       ///< nothing yet (before the first snapshot): no command
  kFresh,
  kLate,
  kPredicted,
};

struct TickPlan {
  Source source = Source::kNone;
  can::SensorSample sample{};  ///< the state to control from (fresh, or predicted)
  bool learn = false;          ///< the period that just ended was measured at both ends and commanded
  bool integrate = false;      ///< PID integrators may integrate this tick
  /// The sample does not directly follow the previous tick's observed one: the PIDs' derivative
  /// memory is to be rebuilt from the sample's rates.
  bool rebase = false;
  Level level = Level::kNominal;
  bool level_changed = false;  ///< the failsafe made a transition this tick
};

struct GuardCounters {
  std::uint64_t fresh_ticks = 0;
  std::uint64_t late_ticks = 0;       ///< snapshots of an earlier tick, predicted forward
  std::uint64_t predicted_ticks = 0;  ///< ticks without a usable snapshot, predicted
  std::uint64_t frozen_snapshots = 0; ///< complete snapshots equal to the previous one
  std::uint64_t non_finite_outputs = 0;  ///< control outputs replaced by the last good command
};

class TickGuard {
 public:
  TickGuard(const FailsafeLimits& limits, double ts_s) noexcept : failsafe_(limits), ts_s_(ts_s) {}

  /// Once per tick, after the port is drained. fresh: the snapshot take() gave (null if none);
  /// rx: the sensor receiver's counters.
  TickPlan plan(std::uint64_t tick, const can::SensorSample* snapshot, const can::RxCounters& rx,
                const TickObservation& health) noexcept;

  /// After the control laws: what was commanded from plan.sample. accel: rX, rY, rZ [m/s^2];
  /// ang_acc: the attitude loop's roll, pitch, yaw acceleration commands [rad/s^2]; sent: the
  /// command reached the port; finite: the control output was finite.
  void commanded(const std::array<double, 3>& accel_mps2, const std::array<double, 3>& ang_acc_radps2,
                 bool sent, bool finite) noexcept;

  [[nodiscard]] const Failsafe& failsafe() const noexcept { return failsafe_; }
  [[nodiscard]] const GuardCounters& counters() const noexcept { return cnt_; }
  /// Reports one missed deadline (the runtime calls it; counted into the failsafe).
  void note_overrun() noexcept { ++overruns_; }
  [[nodiscard]] std::uint32_t overruns() const noexcept { return overruns_; }

 private:
  Reason classify(const can::RxCounters& rx) const noexcept;
  void predict(can::SensorSample& s, std::uint32_t ticks) const noexcept;

  Failsafe failsafe_;
  double ts_s_;
  GuardCounters cnt_{};
  can::RxCounters last_rx_{};
  bool have_state_ = false;
  can::SensorSample state_{};        ///< last sample controlled from (fresh or predicted)
  bool have_observed_ = false;
  can::SensorSample observed_{};     ///< last usable snapshot (for the frozen check)
  std::uint64_t observed_at_ = 0;    ///< task tick it was used at
  bool last_tick_fresh_ = false;     ///< the previous tick controlled from a fresh snapshot ...
  bool last_tick_sent_ = false;      ///< ... and its command reached the port
  bool last_att_measured_ = false;   ///< the previous tick's attitude came in its own frame (0x105)
  bool last_finite_ = true;
  std::array<double, 3> accel_cmd_{};    ///< last rX, rY, rZ
  std::array<double, 3> ang_acc_cmd_{};  ///< last attitude acceleration commands
  std::array<double, 3> accel_offset_{}; ///< measured minus commanded, last observed period
  std::uint32_t overruns_ = 0;
};

}  // namespace windhover::safety
