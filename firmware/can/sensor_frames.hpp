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

struct SensorSample {
  std::array<double, 3> pos_m{};       ///< x, y, z [m]
  std::array<double, 3> vel_mps{};     ///< x, y, z [m/s]
  std::array<double, 3> acc_mps2{};    ///< x, y, z [m/s^2]
  std::array<double, 3> att_rad{};     ///< roll, pitch, yaw [rad]
  std::array<double, 3> rate_radps{};  ///< p, q, r [rad/s]
  std::uint32_t tick = 0;              ///< sample index; only its low 24 bits travel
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
  };
  bool take_snapshot(Snapshot& out) noexcept;

 private:
  RxStatus on_frame(const hal::CanFrame& frame, std::uint64_t rx_us, bool timed) noexcept;
  void abandon_partial_set() noexcept;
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
  RxCounters counters_{};
};

class SensorReceiver : public FrameSetReceiver {
 public:
  explicit SensorReceiver(std::uint8_t max_delta = 2,
                          std::uint64_t max_set_span_us = kDefaultMaxSetSpan_us) noexcept;
  /// Yields the latest complete snapshot once; false when there is none new.
  /// clipped_mask: bit 2*i / 2*i+1 = signal A / B of frame 0x100 + i flagged by the sender.
  bool take(SensorSample& out) noexcept;
  bool take(SensorSample& out, std::uint16_t& clipped_mask) noexcept;
};

class TruthReceiver : public FrameSetReceiver {
 public:
  explicit TruthReceiver(std::uint8_t max_delta = 2,
                         std::uint64_t max_set_span_us = kDefaultMaxSetSpan_us) noexcept;
  bool take(TruthSample& out) noexcept;
  bool take(TruthSample& out, std::uint16_t& clipped_mask) noexcept;
};

}  // namespace windhover::can
