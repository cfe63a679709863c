#include "sitl/fault_injector.hpp"

#include <cmath>
#include <limits>

#include "firmware/can/dronecan.hpp"
#include "firmware/can/sensor_frames.hpp"
#include "firmware/can/signal_table.hpp"

namespace windhover::sitl {
namespace {

bool is_sensor_frame(const hal::CanFrame& f) {
  return !f.extended && !f.remote && !f.error && f.len == can::kE2eFrameLen &&
         can::frame_index(f.id) < can::kSensorFrameCount;
}

bool is_raw_command(const hal::CanFrame& f) {
  can::dronecan::RawCommand cmd;
  can::dronecan::TransferInfo info;
  return can::dronecan::decode_raw_command(f, cmd, info) == can::dronecan::Status::kOk;
}

std::uint32_t get_u24(const hal::CanFrame& f, std::size_t at) {
  return static_cast<std::uint32_t>(f.data[at]) | (static_cast<std::uint32_t>(f.data[at + 1]) << 8) |
         (static_cast<std::uint32_t>(f.data[at + 2]) << 16);
}

// Re-encodes a sensor frame with new raw values, keeping its counter and clipped flags.
void rewrite(hal::CanFrame& f, std::uint32_t raw_a, std::uint32_t raw_b) {
  const can::AliveCounter counter(static_cast<std::uint8_t>(f.data[1] & 0x0Fu));
  const bool ca = (f.data[1] & can::kClippedAMask) != 0;
  const bool cb = (f.data[1] & can::kClippedBMask) != 0;
  f = can::make_e2e_frame(static_cast<std::uint16_t>(f.id), counter, raw_a, raw_b, ca, cb);
}

constexpr double kUsPerS = 1e6;
// reorder: a held frame goes out on its own after one control period.
constexpr std::uint64_t kHoldLimit_us = 10'000;

}  // namespace

FaultInjector::FaultInjector(std::vector<FaultSpec> specs, std::uint64_t seed)
    : specs_(std::move(specs)) {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    std::seed_seq seq{seed, static_cast<std::uint64_t>(i), std::uint64_t{0x5fa17}};
    rng_.emplace_back(seq);
  }
}

bool FaultInjector::draw(std::size_t spec, double p) {
  if (p >= 1.0) return true;
  if (p <= 0.0) return false;
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng_[spec]) < p;
}

void FaultInjector::enqueue(Lane& lane, const hal::CanFrame& f, std::uint64_t due_us,
                            std::uint64_t stamp_us) {
  const Pending p{due_us, seq_++, f, stamp_us};
  auto it = lane.queue.end();
  while (it != lane.queue.begin() && std::prev(it)->due_us > due_us) --it;
  lane.queue.insert(it, p);
}

void FaultInjector::freeze_frame(hal::CanFrame& f) {
  const std::size_t i = can::frame_index(f.id);
  if (!frozen_valid_[i]) {
    frozen_[i] = f;
    frozen_valid_[i] = true;
    return;  // the first frame of the freeze is itself the frozen value
  }
  const std::size_t a = can::kSignalAStartBit / 8u;
  const std::size_t b = can::kSignalBStartBit / 8u;
  // 0x107: rate_r freezes, the sample tick keeps counting (it is not a measurement).
  const std::uint32_t raw_b = i + 1 == can::kSensorFrameCount ? get_u24(f, b) : get_u24(frozen_[i], b);
  rewrite(f, get_u24(frozen_[i], a), raw_b);
  ++cnt_.frozen;
}

void FaultInjector::bias_frame(const FaultSpec& s, hal::CanFrame& f) {
  // Signal k lives in frame k / 2, A for even k, B for odd k.
  const std::size_t frame = s.signal / 2;
  if (can::frame_index(f.id) != frame) return;
  const bool is_a = s.signal % 2 == 0;
  const can::FrameSpec& spec = can::kFrameSpecs[frame];
  const std::size_t a = can::kSignalAStartBit / 8u;
  const std::size_t b = can::kSignalBStartBit / 8u;
  std::uint32_t raw_a = get_u24(f, a);
  std::uint32_t raw_b = get_u24(f, b);
  std::uint32_t& raw = is_a ? raw_a : raw_b;
  const double scale = is_a ? spec.a.scale : spec.b.scale;
  raw = can::encode_signed24(can::decode_signed24(raw, scale) + s.bias, scale).value;
  rewrite(f, raw_a, raw_b);
  ++cnt_.biased;
}

void FaultInjector::offer(const hal::CanFrame& in, LinkDirection dir, std::uint64_t t_us,
                          std::uint64_t stamp_us) {
  ++cnt_.frames;
  Lane& lane = lanes_[static_cast<int>(dir)];
  const double t_s = static_cast<double>(t_us) / kUsPerS;
  hal::CanFrame f = in;
  std::uint64_t due = t_us;
  bool duplicate = false;
  bool hold = false;
  bool any_freeze = false;
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const FaultSpec& s = specs_[i];
    if (s.kind == FaultKind::kFreeze && s.active(t_s)) any_freeze = true;
    if (!s.active(t_s)) continue;
    switch (s.kind) {
      case FaultKind::kDrop:
        if (draw(i, s.probability)) {
          ++cnt_.dropped;
          return;
        }
        break;
      case FaultKind::kBurst:
        ++cnt_.dropped;
        return;
      case FaultKind::kEscLink:
        if (dir == LinkDirection::kToPlant && is_raw_command(f)) {
          ++cnt_.dropped;
          return;
        }
        break;
      case FaultKind::kDelay:
        due += static_cast<std::uint64_t>(std::llround(s.delay_ms * 1000.0));
        ++cnt_.delayed;
        break;
      case FaultKind::kDuplicate:
        if (draw(i, s.probability)) duplicate = true;
        break;
      case FaultKind::kReorder:
        if (draw(i, s.probability)) hold = true;
        break;
      case FaultKind::kBitflip:
        if (draw(i, s.probability) && f.len > 0) {
          const auto bit = std::uniform_int_distribution<unsigned>(0, f.len * 8u - 1u)(rng_[i]);
          f.data[bit / 8u] = static_cast<std::uint8_t>(f.data[bit / 8u] ^ (1u << (bit % 8u)));
          ++cnt_.bitflips;
        }
        break;
      case FaultKind::kFreeze:
        if (dir == LinkDirection::kToFlightController && is_sensor_frame(f)) freeze_frame(f);
        break;
      case FaultKind::kSensorBias:
        if (dir == LinkDirection::kToFlightController && is_sensor_frame(f)) bias_frame(s, f);
        break;
      case FaultKind::kGnssOutage:
      case FaultKind::kImuBiasJump:
      case FaultKind::kGyroStuck:
      case FaultKind::kBaroStep:
      case FaultKind::kMagInterference:
        break;  // the plant's sensor models inject these (sitl/sensors/sensor_faults.hpp)
    }
  }
  const std::uint64_t stamp = stamp_us + (due - t_us);
  if (!any_freeze) {
    for (bool& v : frozen_valid_) v = false;  // a later freeze window starts from fresh values
  }
  if (lane.holding) {
    // The held frame goes out right behind this one.
    enqueue(lane, f, due, stamp);
    if (duplicate) {
      enqueue(lane, f, due, stamp);
      ++cnt_.duplicated;
    }
    enqueue(lane, lane.held.frame, due > lane.held.due_us ? due : lane.held.due_us,
            stamp > lane.held.stamp_us ? stamp : lane.held.stamp_us);
    lane.holding = false;
    return;
  }
  if (hold) {
    lane.held = {due, 0, f, stamp};
    lane.holding = true;
    ++cnt_.reordered;
    return;
  }
  enqueue(lane, f, due, stamp);
  if (duplicate) {
    enqueue(lane, f, due, stamp);
    ++cnt_.duplicated;
  }
}

std::size_t FaultInjector::pending(LinkDirection dir) const noexcept {
  const Lane& lane = lanes_[static_cast<int>(dir)];
  return lane.queue.size() + (lane.holding ? 1u : 0u);
}

std::uint64_t FaultInjector::next_due_us(LinkDirection dir) const noexcept {
  const Lane& lane = lanes_[static_cast<int>(dir)];
  std::uint64_t due = std::numeric_limits<std::uint64_t>::max();
  if (!lane.queue.empty()) due = lane.queue.front().due_us;
  if (lane.holding && lane.held.due_us + kHoldLimit_us < due) due = lane.held.due_us + kHoldLimit_us;
  return due;
}

bool FaultInjector::release(LinkDirection dir, std::uint64_t t_us, hal::ReceivedFrame& out) {
  Lane& lane = lanes_[static_cast<int>(dir)];
  // A frame held for reordering is not kept for ever: after a control period it goes out.
  if (lane.holding && t_us >= lane.held.due_us + kHoldLimit_us) {
    enqueue(lane, lane.held.frame, lane.held.due_us, lane.held.stamp_us);
    lane.holding = false;
  }
  if (lane.queue.empty() || lane.queue.front().due_us > t_us) return false;
  out.frame = lane.queue.front().frame;
  out.timestamp_us = lane.queue.front().stamp_us;
  lane.queue.pop_front();
  return true;
}

bool FaultInjector::release(LinkDirection dir, std::uint64_t t_us, hal::CanFrame& out) {
  hal::ReceivedFrame rf;
  if (!release(dir, t_us, rf)) return false;
  out = rf.frame;
  return true;
}

std::uint64_t FaultyPort::t_us() const noexcept {
  const std::uint64_t now = clock_.now_us();
  return now > origin_us_ ? now - origin_us_ : 0;
}

hal::SendStatus FaultyPort::send(const hal::CanFrame& frame) noexcept {
  if (!outbound_faults_) return inner_.send(frame);
  inj_.offer(frame, out_, t_us());
  last_send_ = hal::SendStatus::kOk;
  flush();
  return last_send_;  // what the bus said about the frames that went out now
}

void FaultyPort::flush() noexcept {
  hal::CanFrame f;
  while (inj_.release(out_, t_us(), f)) {
    const hal::SendStatus st = inner_.send(f);
    if (st != hal::SendStatus::kOk) last_send_ = st;
  }
}

bool FaultyPort::receive(hal::ReceivedFrame& out) noexcept {
  hal::ReceivedFrame rf;
  const std::uint64_t now = t_us();
  while (inner_.receive(rf)) inj_.offer(rf.frame, inbound(), now, rf.timestamp_us);
  return inj_.release(inbound(), now, out);
}

}  // namespace windhover::sitl
