// Encoders and E2E receivers for the project's sensor snapshot (0x100..0x107) and SITL truth
// (0x1F0, 0x1F1) frames. Layout and scales: signal_table.hpp; protection: e2e.hpp.
//
// Sender side (plant): one snapshot = the 8 sensor frames in ID order, all with the same alive
// counter value, 0x107 last; advance the counter once per snapshot. The truth pair has its own
// counter stream. Receiver side (flight task): feed every received frame to on_frame(); a
// snapshot is delivered by take() once 0x107 has been accepted and all 8 frames accepted since
// the previous snapshot carry 0x107's counter value and belong to the same cycle.
//
// Same cycle: the 4-bit alive counter repeats every 15 cycles, so equal counters alone do not
// prove two frames were sent together (a lone 0x100 of cycle n and 0x101..0x107 of cycle n + 15
// carry the same counter). The receiver therefore also uses the receive times: a set whose
// frames arrived more than max_set_span_us apart is abandoned, and a frame of a slot the
// partial set already holds starts a new cycle unless it is a duplicate (same counter, within
// the span). Without receive times (on_frame(CanFrame)) such a repeated slot always starts a
// new cycle: a duplicated frame then costs its set, an aliased one can never complete it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/can/e2e.hpp"
#include "firmware/can/signal_table.hpp"
#include "firmware/math/guarded.hpp"
#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"  // ReceivedFrame

namespace windhover::can {

/// Every frame of 0x100..0x107.
inline constexpr std::uint8_t kAllSensorFrames = 0xFFu;

struct SensorSample {
  std::array<double, 3> pos_m{};       ///< x, y, z [m]
  std::array<double, 3> vel_mps{};     ///< x, y, z [m/s]
  std::array<double, 3> acc_mps2{};    ///< x, y, z [m/s^2]
  std::array<double, 3> att_rad{};     ///< roll, pitch, yaw [rad]
  std::array<double, 3> rate_radps{};  ///< p, q, r [rad/s]
  std::uint32_t tick = 0;              ///< sample index; only its low 24 bits travel
  /// Bit i: frame 0x100 + i arrived in this snapshot's cycle (its two signals are measured);
  /// clear: its signals are last values carried one period by the receiver's hold rule
  /// (SignalHold). Not on the wire; the encoders ignore it.
  std::uint8_t fresh_frames = kAllSensorFrames;
};

struct TruthSample {
  double mass_kg = 0.0;                ///< true total mass [kg]
  std::array<double, 3> dist_mps2{};   ///< wind disturbance accelerations x, y, z [m/s^2]
};

inline constexpr std::uint32_t kTickModulus = 1u << 24;

// ---- Single values and frames ------------------------------------------------------------------

/// raw = round(value / scale) saturated to signed 24 bits [-2^23, 2^23 - 1]; NaN -> 0 and
/// +-Inf -> limit, all flagged. raw is returned as its 24-bit two's-complement pattern.
math::Guarded<std::uint32_t> encode_signed24(double value, double scale) noexcept;
/// Physical value of a 24-bit two's-complement pattern: sign_extend(raw) * scale.
double decode_signed24(std::uint32_t raw24, double scale) noexcept;

/// Builds one protected frame: ID, DLC 8, CRC, counter, flags, the two 24-bit raw patterns.
hal::CanFrame make_e2e_frame(std::uint16_t id, AliveCounter counter, std::uint32_t raw_a24,
                             std::uint32_t raw_b24, bool clipped_a, bool clipped_b) noexcept;

// ---- Snapshot encoders -------------------------------------------------------------------------

/// Fills out with 0x100..0x107 (in that order) for one counter value; returns how many of the
/// 15 scaled fields were clipped (tick is taken modulo 2^24, never clipped).
std::size_t encode_sensor_frames(const SensorSample& sample, AliveCounter counter,
                                 std::array<hal::CanFrame, kSensorFrameCount>& out) noexcept;
/// Fills out with 0x1F0, 0x1F1; returns how many of the 4 fields were clipped.
std::size_t encode_truth_frames(const TruthSample& truth, AliveCounter counter,
                                std::array<hal::CanFrame, kTruthFrameCount>& out) noexcept;

// ---- Receivers ---------------------------------------------------------------------------------

/// Receiver statistics, in frames unless noted. A frame lands in exactly one of ok, bad_crc,
/// repeated, wrong_sequence, bad_dlc, malformed, unknown_id.
struct RxCounters {
  std::uint32_t ok = 0;              ///< accepted (first, OK and some-lost frames)
  std::uint32_t bad_crc = 0;
  std::uint32_t repeated = 0;        ///< delta 0
  std::uint32_t lost = 0;            ///< frames skipped by some-lost deltas (delta - 1 each)
  std::uint32_t wrong_sequence = 0;  ///< delta > max_delta
  std::uint32_t bad_dlc = 0;
  std::uint32_t malformed = 0;       ///< counter 15 or reserved bits set under a valid CRC
  std::uint32_t unknown_id = 0;      ///< other IDs, extended, remote and error frames
  /// Partial sets dropped [sets]: the closing frame came (accepted or rejected) while frames of
  /// its set were missing, or frames of a new counter value or a new cycle began while a set
  /// was partial.
  std::uint32_t incomplete_snapshot = 0;
  std::uint32_t snapshots = 0;            ///< complete sets [sets]
  /// Sets delivered with some frames missing, their signals carried by the hold rule (only a
  /// SensorReceiver with a SignalHold) [sets]; each also counts one incomplete_snapshot.
  std::uint32_t partial_snapshots = 0;
  /// Sets with frames missing that could not be delivered: a missing frame's last value older
  /// than the hold bound, or no earlier set to hold from [sets].
  std::uint32_t held_too_old = 0;
  std::uint32_t overwritten = 0;          ///< complete sets replaced before take() [sets]
  std::uint32_t sender_clipped = 0;       ///< clipped flags set in accepted frames [fields]
};

/// E2E profile-1 receiver for a run of consecutive kFrameSpecs entries forming one set; the
/// last entry closes the set. Use SensorReceiver / TruthReceiver.
class FrameSetReceiver {
 public:
  static constexpr std::size_t kMaxFrames = 8;

  /// Frames of one set are sent back to back; the alive counter repeats after 15 cycles
  /// (150 ms at Ts = 10 ms). Frames further apart than this cannot be of one cycle; bus and
  /// scheduling delays that spread one set stay far below it [us].
  static constexpr std::uint64_t kDefaultMaxSetSpan_us = 100'000;

  /// Checks one received frame (with its receive time) and stores its values when accepted.
  /// Never fails hard.
  RxStatus on_frame(const hal::ReceivedFrame& frame) noexcept;
  /// The same without a receive time (see the file comment for what that costs).
  RxStatus on_frame(const hal::CanFrame& frame) noexcept;
  [[nodiscard]] const RxCounters& counters() const noexcept { return counters_; }
  /// Forgets counters' state and any partial or pending set (statistics are kept).
  void resync() noexcept;

 protected:
  /// first/count select kFrameSpecs[first, first + count) (clamped to the table and to
  /// kMaxFrames); max_delta as E2eCounterCheck.
  FrameSetReceiver(std::size_t first, std::size_t count, std::uint8_t max_delta,
                   std::uint64_t max_set_span_us) noexcept;

  struct Slot {
    E2eCounterCheck check;
    std::uint32_t raw_a = 0;
    std::uint32_t raw_b = 0;
    std::uint8_t flags = 0;  ///< byte 1 bits 4..5
  };
  /// Raw values of the last complete set, slot by slot.
  struct Snapshot {
    std::array<std::uint32_t, kMaxFrames> raw_a{};
    std::array<std::uint32_t, kMaxFrames> raw_b{};
    std::uint16_t clipped_mask = 0;  ///< bit 2*i: slot i signal A, bit 2*i+1: signal B
    std::uint8_t counter = 0;
    std::uint16_t fresh_mask = 0;    ///< slots accepted in this set (all of them when complete)
  };
  bool take_snapshot(Snapshot& out) noexcept;
  /// Partial delivery (SensorReceiver with a SignalHold): a set that closes with frames missing,
  /// or is still open when take() comes, is delivered with the slots it has (fresh_mask) instead
  /// of being dropped; a set of the counter value delivered last is never delivered again.
  void set_partial_delivery(bool on) noexcept { partial_ = on; }
  [[nodiscard]] bool full_set(std::uint16_t mask) const noexcept {
    return mask == static_cast<std::uint16_t>((1u << count_) - 1u);
  }
  RxCounters& mutable_counters() noexcept { return counters_; }

 private:
  RxStatus on_frame(const hal::CanFrame& frame, std::uint64_t rx_us, bool timed) noexcept;
  void abandon_partial_set() noexcept;
  /// The closing frame was refused (bad DLC, CRC, malformed, sequence).
  void close_without_frame() noexcept;
  /// Partial delivery: the open set becomes the pending one, with the slots it holds.
  void deliver_partial_set() noexcept;
  /// Abandons the partial set when the frame for `slot` (counter, rx_us) cannot be of its cycle.
  void start_cycle_if_new(std::size_t slot, std::uint8_t counter, std::uint64_t rx_us,
                          bool timed) noexcept;

  std::size_t first_;
  std::size_t count_;
  std::uint64_t max_set_span_us_;
  std::uint64_t set_start_us_ = 0;  ///< receive time of the partial set's first frame
  std::array<Slot, kMaxFrames> slots_{};
  std::uint8_t set_counter_ = 0;
  std::uint16_t set_mask_ = 0;  ///< slots accepted with set_counter_ since the last close
  Snapshot pending_{};
  bool has_pending_ = false;
  bool partial_ = false;
  bool have_taken_ = false;
  std::uint8_t taken_counter_ = 0;  ///< counter value of the last set take_snapshot() gave
  RxCounters counters_{};
};

/// The hold rule of a SensorReceiver (docs/can-protocol.md, "Frames lost from a snapshot"): a
/// snapshot with frames missing is still delivered when every missing frame arrived in the
/// previous cycle (its last value is one period old, the bound; that cycle's snapshot need not
/// have been delivered itself); its signals are then
/// - accelerations (0x103, acc_z of 0x104) and rates (0x106, rate_r of 0x107): held;
/// - velocities (0x102, vel_z of 0x101): the last value plus the acceleration times Ts;
/// - positions (0x100, pos_z of 0x101) and angles (0x105, yaw of 0x104): the last value plus
///   the mean of the last and the current velocity (rate) times Ts (the current one alone, and
///   for positions the acceleration's term, when the last velocity or rate is beyond the bound);
/// - tick (0x107): the last tick plus one.
/// Older than that, the snapshot is not delivered and the tick guard decides (predicted tick,
/// failsafe). ts_s = 0: no hold, a snapshot with a frame missing is dropped whole.
struct SignalHold {
  double ts_s = 0.0;  ///< the sender's period (one cycle) [s]
  static constexpr std::uint32_t kMaxAgeCycles = 1;  ///< a held value is at most one cycle old
};

class SensorReceiver : public FrameSetReceiver {
 public:
  explicit SensorReceiver(std::uint8_t max_delta = 2,
                          std::uint64_t max_set_span_us = kDefaultMaxSetSpan_us,
                          SignalHold hold = SignalHold{}) noexcept;
  /// Yields the latest complete snapshot once; false when there is none new. With a hold
  /// (SignalHold::ts_s > 0) also a snapshot with frames missing, completed by the hold rule
  /// (out.fresh_frames says which frames came). Called once per control period: a held value
  /// must come from the set the previous call took.
  /// clipped_mask: bit 2*i / 2*i+1 = signal A / B of frame 0x100 + i flagged by the sender.
  bool take(SensorSample& out) noexcept;
  bool take(SensorSample& out, std::uint16_t& clipped_mask) noexcept;

 private:
  /// Completes a partial snapshot from last_ by the hold rule; false if it cannot (then the
  /// frames it has still become the last values).
  bool hold_missing(const Snapshot& snap, SensorSample& s) noexcept;

  static constexpr std::uint32_t kNeverCycles = 0xFFFFu;  ///< "no value within reach"
  SignalHold hold_;
  bool have_set_ = false;       ///< a set has been taken (delivered or not)
  /// Each signal's last value: of the last set taken, or carried from before for the frames
  /// that set missed (age_ says how old).
  SensorSample last_{};
  std::uint8_t last_counter_ = 0;  ///< counter value of the last set taken
  std::array<std::uint32_t, kSensorFrameCount> age_{};  ///< cycles since each frame last came
  std::uint32_t takes_since_set_ = 0;  ///< take() calls since the last one that had a set
};

class TruthReceiver : public FrameSetReceiver {
 public:
  explicit TruthReceiver(std::uint8_t max_delta = 2,
                         std::uint64_t max_set_span_us = kDefaultMaxSetSpan_us) noexcept;
  bool take(TruthSample& out) noexcept;
  bool take(TruthSample& out, std::uint16_t& clipped_mask) noexcept;
};

}  // namespace windhover::can
