#include "firmware/can/mocap_frames.hpp"

namespace windhover::can {

namespace {
constexpr std::uint32_t kMask24 = 0xFFFFFFu;

std::size_t encode_pair(const FrameSpec& f, double a, double b, AliveCounter counter,
                        hal::CanFrame& out) noexcept {
  const auto ea = encode_signed24(a, f.a.scale);
  const auto eb = encode_signed24(b, f.b.scale);
  out = make_e2e_frame(f.id, counter, ea.value, eb.value, ea.intervened, eb.intervened);
  return (ea.intervened ? 1u : 0u) + (eb.intervened ? 1u : 0u);
}
}  // namespace

std::size_t encode_mocap_frames(const MocapFrameSample& s, AliveCounter counter,
                                std::array<hal::CanFrame, kMocapFrameCount>& out) noexcept {
  constexpr std::size_t m = kMocapFirstFrame;
  std::size_t clipped = 0;
  clipped += encode_pair(kFrameSpecs[m], s.pos_m[0], s.pos_m[1], counter, out[0]);
  clipped += encode_pair(kFrameSpecs[m + 1], s.pos_m[2], s.quat_wxyz[0], counter, out[1]);
  clipped += encode_pair(kFrameSpecs[m + 2], s.quat_wxyz[1], s.quat_wxyz[2], counter, out[2]);
  const FrameSpec& last = kFrameSpecs[m + 3];
  const auto qz = encode_signed24(s.quat_wxyz[3], last.a.scale);
  out[3] = make_e2e_frame(last.id, counter, qz.value, s.valid_tick & kMask24, qz.intervened, false);
  clipped += qz.intervened ? 1u : 0u;
  return clipped;
}

MocapReceiver::MocapReceiver(std::uint8_t max_delta, std::uint64_t max_set_span_us) noexcept
    : FrameSetReceiver(kMocapFirstFrame, kMocapFrameCount, max_delta, max_set_span_us) {}

bool MocapReceiver::take(MocapFrameSample& out) noexcept {
  Snapshot snap;
  if (!take_snapshot(snap)) return false;
  constexpr std::size_t m = kMocapFirstFrame;
  const auto a = [&](std::size_t i) { return decode_signed24(snap.raw_a[i], kFrameSpecs[m + i].a.scale); };
  const auto b = [&](std::size_t i) { return decode_signed24(snap.raw_b[i], kFrameSpecs[m + i].b.scale); };
  MocapFrameSample s;
  s.pos_m = {a(0), b(0), a(1)};
  s.quat_wxyz = {b(1), a(2), b(2), a(3)};
  s.valid_tick = snap.raw_b[3] & kMask24;
  out = s;
  return true;
}

}  // namespace windhover::can
