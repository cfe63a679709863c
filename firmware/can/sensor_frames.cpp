#include "firmware/can/sensor_frames.hpp"

#include "firmware/math/saturate.hpp"

namespace windhover::can {
namespace {

constexpr std::uint32_t kMask24 = 0xFFFFFFu;
constexpr std::size_t kIdxAByte = kSignalAStartBit / 8u;
constexpr std::size_t kIdxBByte = kSignalBStartBit / 8u;

void put_u24(std::array<std::uint8_t, 8>& d, std::size_t at, std::uint32_t v) noexcept {
  d[at] = static_cast<std::uint8_t>(v & 0xFFu);
  d[at + 1] = static_cast<std::uint8_t>((v >> 8) & 0xFFu);
  d[at + 2] = static_cast<std::uint8_t>((v >> 16) & 0xFFu);
}

std::uint32_t get_u24(const std::array<std::uint8_t, 8>& d, std::size_t at) noexcept {
  return static_cast<std::uint32_t>(d[at]) | (static_cast<std::uint32_t>(d[at + 1]) << 8) |
         (static_cast<std::uint32_t>(d[at + 2]) << 16);
}

/// Encodes the two values of frame spec f; returns the number clipped.
std::size_t encode_pair(const FrameSpec& f, double a, double b, AliveCounter counter,
                        hal::CanFrame& out) noexcept {
  const auto ea = encode_signed24(a, f.a.scale);
  const auto eb = encode_signed24(b, f.b.scale);
  out = make_e2e_frame(f.id, counter, ea.value, eb.value, ea.intervened, eb.intervened);
  return (ea.intervened ? 1u : 0u) + (eb.intervened ? 1u : 0u);
}

std::size_t popcount2(std::uint8_t flags) noexcept {
  return ((flags & kClippedAMask) != 0 ? 1u : 0u) + ((flags & kClippedBMask) != 0 ? 1u : 0u);
}

std::uint16_t slot_flag_bits(std::uint8_t flags, std::size_t slot) noexcept {
  std::uint16_t bits = 0;
  if ((flags & kClippedAMask) != 0) bits = static_cast<std::uint16_t>(bits | 1u);
  if ((flags & kClippedBMask) != 0) bits = static_cast<std::uint16_t>(bits | 2u);
  return static_cast<std::uint16_t>(bits << (2u * slot));
}

}  // namespace

math::Guarded<std::uint32_t> encode_signed24(double value, double scale) noexcept {
  const auto g = math::saturate_signed_bits<kValueBits>(value / scale);
  // Modular int32 -> uint32 conversion (well defined), then keep the 24-bit pattern.
  return {static_cast<std::uint32_t>(g.value) & kMask24, g.intervened};
}

double decode_signed24(std::uint32_t raw24, double scale) noexcept {
  const std::uint32_t r = raw24 & kMask24;
  const std::int32_t v =
      static_cast<std::int32_t>(r) - ((r & 0x800000u) != 0 ? static_cast<std::int32_t>(kTickModulus) : 0);
  return static_cast<double>(v) * scale;
}

hal::CanFrame make_e2e_frame(std::uint16_t id, AliveCounter counter, std::uint32_t raw_a24,
                             std::uint32_t raw_b24, bool clipped_a, bool clipped_b) noexcept {
  hal::CanFrame f;
  f.id = id;
  f.len = kE2eFrameLen;
  std::uint8_t b1 = counter.value();
  if (clipped_a) b1 = static_cast<std::uint8_t>(b1 | kClippedAMask);
  if (clipped_b) b1 = static_cast<std::uint8_t>(b1 | kClippedBMask);
  f.data[1] = b1;
  put_u24(f.data, kIdxAByte, raw_a24 & kMask24);
  put_u24(f.data, kIdxBByte, raw_b24 & kMask24);
  f.data[0] = e2e_crc(id, f.data);
  return f;
}

std::size_t encode_sensor_frames(const SensorSample& s, AliveCounter counter,
                                 std::array<hal::CanFrame, kSensorFrameCount>& out) noexcept {
  std::size_t clipped = 0;
  clipped += encode_pair(kFrameSpecs[0], s.pos_m[0], s.pos_m[1], counter, out[0]);
  clipped += encode_pair(kFrameSpecs[1], s.pos_m[2], s.vel_mps[2], counter, out[1]);
  clipped += encode_pair(kFrameSpecs[2], s.vel_mps[0], s.vel_mps[1], counter, out[2]);
  clipped += encode_pair(kFrameSpecs[3], s.acc_mps2[0], s.acc_mps2[1], counter, out[3]);
  clipped += encode_pair(kFrameSpecs[4], s.acc_mps2[2], s.att_rad[2], counter, out[4]);
  clipped += encode_pair(kFrameSpecs[5], s.att_rad[0], s.att_rad[1], counter, out[5]);
  clipped += encode_pair(kFrameSpecs[6], s.rate_radps[0], s.rate_radps[1], counter, out[6]);
  // 0x107: rate_r scaled, tick unsigned modulo 2^24 (a wrapping sample index, not a measurement).
  const FrameSpec& f7 = kFrameSpecs[7];
  const auto r = encode_signed24(s.rate_radps[2], f7.a.scale);
  out[7] = make_e2e_frame(f7.id, counter, r.value, s.tick % kTickModulus, r.intervened, false);
  clipped += r.intervened ? 1u : 0u;
  return clipped;
}

std::size_t encode_truth_frames(const TruthSample& t, AliveCounter counter,
                                std::array<hal::CanFrame, kTruthFrameCount>& out) noexcept {
  std::size_t clipped = 0;
  clipped += encode_pair(kFrameSpecs[8], t.mass_kg, t.dist_mps2[2], counter, out[0]);
  clipped += encode_pair(kFrameSpecs[9], t.dist_mps2[0], t.dist_mps2[1], counter, out[1]);
  return clipped;
}

// ---- FrameSetReceiver ---------------------------------------------------------------------------

FrameSetReceiver::FrameSetReceiver(std::size_t first, std::size_t count,
                                   std::uint8_t max_delta, std::uint64_t max_set_span_us) noexcept
    : first_(first < kFrameCount ? first : kFrameCount),
      count_(count > kMaxFrames ? kMaxFrames : count),
      max_set_span_us_(max_set_span_us) {
  if (first_ + count_ > kFrameCount) count_ = kFrameCount - first_;
  for (Slot& s : slots_) s.check = E2eCounterCheck(max_delta);
}

void FrameSetReceiver::resync() noexcept {
  for (Slot& s : slots_) s.check.reset();
  set_mask_ = 0;
  has_pending_ = false;
}

RxStatus FrameSetReceiver::on_frame(const hal::ReceivedFrame& rf) noexcept {
  return on_frame(rf.frame, rf.timestamp_us, true);
}

RxStatus FrameSetReceiver::on_frame(const hal::CanFrame& frame) noexcept {
  return on_frame(frame, 0, false);
}

void FrameSetReceiver::start_cycle_if_new(std::size_t slot, std::uint8_t counter,
                                          std::uint64_t rx_us, bool timed) noexcept {
  if (set_mask_ == 0) return;
  // Either side of the set's first frame: receive stamps of one set need not be in order (a
  // SocketCAN port converts each receive batch's stamps with its own clock pair, so a frame of a
  // later batch may read a few microseconds earlier).
  const std::uint64_t apart = rx_us >= set_start_us_ ? rx_us - set_start_us_ : set_start_us_ - rx_us;
  const bool within_span = apart <= max_set_span_us_;
  if (timed && !within_span) {
    abandon_partial_set();  // too long after the set's first frame: another cycle
    return;
  }
  if ((set_mask_ & (1u << slot)) == 0) return;
  // The set already holds this slot: a duplicate of that frame, or a frame of a later cycle
  // (15 cycles on, the counter is the same again).
  const bool duplicate = timed && counter == set_counter_;
  if (!duplicate) abandon_partial_set();
}

RxStatus FrameSetReceiver::on_frame(const hal::CanFrame& frame, std::uint64_t rx_us,
                                    bool timed) noexcept {
  const std::size_t idx = frame_index(frame.id);
  if (frame.extended || frame.remote || frame.error || idx < first_ || idx >= first_ + count_) {
    ++counters_.unknown_id;
    return RxStatus::kUnknownId;
  }
  const std::size_t slot = idx - first_;
  const bool closes_set = slot + 1 == count_;
  if (frame.len != kE2eFrameLen) {
    ++counters_.bad_dlc;
    if (closes_set) close_without_frame();
    return RxStatus::kBadDlc;
  }
  if (e2e_crc(kFrameSpecs[idx].id, frame.data) != frame.data[0]) {
    ++counters_.bad_crc;
    if (closes_set) close_without_frame();
    return RxStatus::kBadCrc;
  }
  const auto counter = static_cast<std::uint8_t>(frame.data[1] & 0x0Fu);
  if (counter >= AliveCounter::kModulus || (frame.data[1] & kReservedMask) != 0) {
    ++counters_.malformed;
    if (closes_set) close_without_frame();
    return RxStatus::kMalformed;
  }
  start_cycle_if_new(slot, counter, rx_us, timed);
  Slot& s = slots_[slot];
  const E2eCounterCheck::Result r = s.check.check(counter);
  switch (r.status) {
    case RxStatus::kRepeated: ++counters_.repeated; break;
    case RxStatus::kWrongSequence: ++counters_.wrong_sequence; break;
    case RxStatus::kOkSomeLost: counters_.lost += r.lost; break;
    default: break;
  }
  if (!accepted(r.status)) {
    if (closes_set) close_without_frame();
    return r.status;
  }
  ++counters_.ok;
  s.flags = static_cast<std::uint8_t>(frame.data[1] & (kClippedAMask | kClippedBMask));
  counters_.sender_clipped += static_cast<std::uint32_t>(popcount2(s.flags));
  s.raw_a = get_u24(frame.data, kIdxAByte);
  s.raw_b = get_u24(frame.data, kIdxBByte);
  if (set_mask_ == 0 || counter != set_counter_) {
    abandon_partial_set();
    set_counter_ = counter;
    set_start_us_ = rx_us;
  }
  set_mask_ = static_cast<std::uint16_t>(set_mask_ | (1u << slot));
  if (closes_set) {
    if (full_set(set_mask_)) {
      if (has_pending_) ++counters_.overwritten;
      Snapshot snap;
      for (std::size_t i = 0; i < count_; ++i) {
        snap.raw_a[i] = slots_[i].raw_a;
        snap.raw_b[i] = slots_[i].raw_b;
        snap.clipped_mask = static_cast<std::uint16_t>(snap.clipped_mask |
                                                       slot_flag_bits(slots_[i].flags, i));
      }
      snap.counter = counter;
      snap.fresh_mask = set_mask_;
      pending_ = snap;
      has_pending_ = true;
      ++counters_.snapshots;
    } else if (partial_) {
      deliver_partial_set();
    } else {
      ++counters_.incomplete_snapshot;
    }
    set_mask_ = 0;
  }
  return r.status;
}

void FrameSetReceiver::deliver_partial_set() noexcept {
  if (set_mask_ == 0) return;
  ++counters_.incomplete_snapshot;  // it did not complete, whatever the hold makes of it
  // A set of the cycle delivered last (its remaining frames, after take() closed it early)
  // is nothing new.
  if (!(have_taken_ && set_counter_ == taken_counter_)) {
    if (has_pending_) ++counters_.overwritten;
    Snapshot snap;
    for (std::size_t i = 0; i < count_; ++i) {
      if ((set_mask_ & (1u << i)) == 0) continue;
      snap.raw_a[i] = slots_[i].raw_a;
      snap.raw_b[i] = slots_[i].raw_b;
      snap.clipped_mask = static_cast<std::uint16_t>(snap.clipped_mask |
                                                     slot_flag_bits(slots_[i].flags, i));
    }
    snap.counter = set_counter_;
    snap.fresh_mask = set_mask_;
    pending_ = snap;
    has_pending_ = true;
  }
  set_mask_ = 0;
}

void FrameSetReceiver::close_without_frame() noexcept {
  // The closing frame came but was refused: with partial delivery the set is what it has (the
  // refused frame counts as lost), else it cannot complete.
  if (partial_) {
    deliver_partial_set();
  } else {
    abandon_partial_set();
  }
}

void FrameSetReceiver::abandon_partial_set() noexcept {
  if (set_mask_ != 0) ++counters_.incomplete_snapshot;
  set_mask_ = 0;
}

bool FrameSetReceiver::take_snapshot(Snapshot& out) noexcept {
  // Partial delivery: a set still open now (its closing frame lost) is what this cycle gave.
  if (partial_ && !has_pending_) deliver_partial_set();
  if (!has_pending_) return false;
  out = pending_;
  has_pending_ = false;
  have_taken_ = true;
  taken_counter_ = out.counter;
  return true;
}

// ---- SensorReceiver / TruthReceiver -------------------------------------------------------------

SensorReceiver::SensorReceiver(std::uint8_t max_delta, std::uint64_t max_set_span_us,
                               SignalHold hold) noexcept
    : FrameSetReceiver(0, kSensorFrameCount, max_delta, max_set_span_us), hold_(hold) {
  set_partial_delivery(hold_.ts_s > 0.0);
  age_.fill(kNeverCycles);
}

bool SensorReceiver::take(SensorSample& out) noexcept {
  std::uint16_t ignored = 0;
  return take(out, ignored);
}

bool SensorReceiver::take(SensorSample& out, std::uint16_t& clipped_mask) noexcept {
  ++takes_since_set_;
  Snapshot snap;
  if (!take_snapshot(snap)) return false;
  const auto a = [&](std::size_t i) { return decode_signed24(snap.raw_a[i], kFrameSpecs[i].a.scale); };
  const auto b = [&](std::size_t i) { return decode_signed24(snap.raw_b[i], kFrameSpecs[i].b.scale); };
  SensorSample s;
  s.pos_m = {a(0), b(0), a(1)};
  s.vel_mps = {a(2), b(2), b(1)};
  s.acc_mps2 = {a(3), b(3), a(4)};
  s.att_rad = {a(5), b(5), b(4)};
  s.rate_radps = {a(6), b(6), a(7)};
  s.tick = snap.raw_b[7] & kMask24;
  s.fresh_frames = static_cast<std::uint8_t>(snap.fresh_mask & kAllSensorFrames);
  if (full_set(snap.fresh_mask)) {
    age_ = {};
    last_ = s;
    last_counter_ = snap.counter;
    have_set_ = true;
    takes_since_set_ = 0;
  } else if (!hold_missing(snap, s)) {
    ++mutable_counters().held_too_old;
    return false;
  } else {
    ++mutable_counters().partial_snapshots;
  }
  out = s;
  clipped_mask = snap.clipped_mask;
  return true;
}

bool SensorReceiver::hold_missing(const Snapshot& snap, SensorSample& s) noexcept {
  const auto missing = [&](std::size_t frame) { return (snap.fresh_mask & (1u << frame)) == 0; };
  // Cycles since the set the previous take() gave (delivered or not); "many" when that take()
  // gave none or there was no set before.
  const bool follows = have_set_ && takes_since_set_ == 1;
  const std::uint32_t cycles =
      follows ? (static_cast<std::uint32_t>(snap.counter) + AliveCounter::kModulus - last_counter_) %
                    AliveCounter::kModulus
              : kNeverCycles;
  // The age of each frame's last value now, and whether the last value of a frame was within
  // the bound in the previous cycle (a helper for the trapezoid below).
  std::array<std::uint32_t, kSensorFrameCount> age{};
  std::array<bool, kSensorFrameCount> prev_ok{};
  bool deliverable = cycles != 0;
  for (std::size_t i = 0; i < kSensorFrameCount; ++i) {
    prev_ok[i] = cycles == 1 && age_[i] <= SignalHold::kMaxAgeCycles;
    if (!missing(i)) continue;
    age[i] = age_[i] > kNeverCycles - cycles ? kNeverCycles : age_[i] + cycles;
    if (age[i] > SignalHold::kMaxAgeCycles) deliverable = false;
  }
  SensorSample& p = last_;
  if (!deliverable) {
    // Not delivered; still, the frames that came are the last values the next cycle holds from.
    if (!missing(0)) { p.pos_m[0] = s.pos_m[0]; p.pos_m[1] = s.pos_m[1]; }
    if (!missing(1)) { p.pos_m[2] = s.pos_m[2]; p.vel_mps[2] = s.vel_mps[2]; }
    if (!missing(2)) { p.vel_mps[0] = s.vel_mps[0]; p.vel_mps[1] = s.vel_mps[1]; }
    if (!missing(3)) { p.acc_mps2[0] = s.acc_mps2[0]; p.acc_mps2[1] = s.acc_mps2[1]; }
    if (!missing(4)) { p.acc_mps2[2] = s.acc_mps2[2]; p.att_rad[2] = s.att_rad[2]; }
    if (!missing(5)) { p.att_rad[0] = s.att_rad[0]; p.att_rad[1] = s.att_rad[1]; }
    if (!missing(6)) { p.rate_radps[0] = s.rate_radps[0]; p.rate_radps[1] = s.rate_radps[1]; }
    if (!missing(7)) { p.rate_radps[2] = s.rate_radps[2]; p.tick = s.tick; }
    age_ = age;
    last_counter_ = snap.counter;
    have_set_ = true;
    takes_since_set_ = 0;
    return false;
  }
  const double ts = hold_.ts_s;
  // Accelerations and rates: held (the sensor's mean over a period changes slowly against the
  // one period it is carried).
  if (missing(3)) { s.acc_mps2[0] = p.acc_mps2[0]; s.acc_mps2[1] = p.acc_mps2[1]; }
  if (missing(4)) s.acc_mps2[2] = p.acc_mps2[2];
  if (missing(6)) { s.rate_radps[0] = p.rate_radps[0]; s.rate_radps[1] = p.rate_radps[1]; }
  if (missing(7)) s.rate_radps[2] = p.rate_radps[2];
  // Velocities: integrated over the period with this period's (measured or held) acceleration.
  if (missing(2)) {
    s.vel_mps[0] = p.vel_mps[0] + s.acc_mps2[0] * ts;
    s.vel_mps[1] = p.vel_mps[1] + s.acc_mps2[1] * ts;
  }
  if (missing(1)) s.vel_mps[2] = p.vel_mps[2] + s.acc_mps2[2] * ts;
  // Positions and angles: the trapezoid of the last and this period's velocity (rate); when
  // the last velocity (rate) was itself beyond the bound, this one alone (for a position with
  // this acceleration: exact for a constant one).
  const auto integrate = [ts](double x, bool last_ok, double d0, double d1, double dd) {
    return last_ok ? x + 0.5 * (d0 + d1) * ts : x + d1 * ts - 0.5 * dd * ts * ts;
  };
  if (missing(0)) {
    s.pos_m[0] = integrate(p.pos_m[0], prev_ok[2], p.vel_mps[0], s.vel_mps[0], s.acc_mps2[0]);
    s.pos_m[1] = integrate(p.pos_m[1], prev_ok[2], p.vel_mps[1], s.vel_mps[1], s.acc_mps2[1]);
  }
  if (missing(1)) s.pos_m[2] = integrate(p.pos_m[2], true, p.vel_mps[2], s.vel_mps[2], 0.0);
  if (missing(5)) {
    s.att_rad[0] = integrate(p.att_rad[0], prev_ok[6], p.rate_radps[0], s.rate_radps[0], 0.0);
    s.att_rad[1] = integrate(p.att_rad[1], prev_ok[6], p.rate_radps[1], s.rate_radps[1], 0.0);
  }
  if (missing(4)) s.att_rad[2] = integrate(p.att_rad[2], prev_ok[7], p.rate_radps[2], s.rate_radps[2], 0.0);
  if (missing(7)) s.tick = (p.tick + cycles) % kTickModulus;
  age_ = age;
  last_ = s;
  last_counter_ = snap.counter;
  have_set_ = true;
  takes_since_set_ = 0;
  return true;
}

TruthReceiver::TruthReceiver(std::uint8_t max_delta, std::uint64_t max_set_span_us) noexcept
    : FrameSetReceiver(kSensorFrameCount, kTruthFrameCount, max_delta, max_set_span_us) {}

bool TruthReceiver::take(TruthSample& out) noexcept {
  std::uint16_t ignored = 0;
  return take(out, ignored);
}

bool TruthReceiver::take(TruthSample& out, std::uint16_t& clipped_mask) noexcept {
  Snapshot snap;
  if (!take_snapshot(snap)) return false;
  const std::size_t m = kSensorFrameCount;      // kFrameSpecs index of 0x1F0
  const std::size_t d = kSensorFrameCount + 1;  // 0x1F1
  TruthSample t;
  t.mass_kg = decode_signed24(snap.raw_a[0], kFrameSpecs[m].a.scale);
  t.dist_mps2 = {decode_signed24(snap.raw_a[1], kFrameSpecs[d].a.scale),
                 decode_signed24(snap.raw_b[1], kFrameSpecs[d].b.scale),
                 decode_signed24(snap.raw_b[0], kFrameSpecs[m].b.scale)};
  out = t;
  clipped_mask = snap.clipped_mask;
  return true;
}

}  // namespace windhover::can
