// libFuzzer target: the E2E receivers of the sensor snapshot (0x100..0x107) and truth pair
// (0x1F0, 0x1F1), and the 24-bit decoder behind them (firmware/can/sensor_frames.hpp).
//
// The input drives a simulated sender and bus. Its first byte picks the receivers' max_delta,
// whether frames carry receive times (on_frame(ReceivedFrame)) or not, and how late a frame
// may arrive. Then, 3 bytes per event: which frame and how many cycles the sender moves on,
// its delay, and whether it is corrupted (one bit flipped), replaced by a frame of the
// fuzzer's own bytes, and whether the flight task takes a snapshot after it. Cycle n is sent
// at n * 10 ms with the counter n mod 15 and the value n in both of its signals, so a
// snapshot tells which cycle each of its frames came from. Events are delivered in receive
// order, every frame to both receivers, as the flight task does.
//
// Properties:
//  - each frame lands in exactly one of the receiver's frame counters;
//  - a frame with a flipped bit is never accepted (CRC-8 detects every single-bit error);
//  - a snapshot holds, slot by slot, the values of the last frame the receiver accepted for
//    that slot when the set closed; decoded values are finite and the tick is 0x107's;
//  - with receive times, the frames of a snapshot arrived within the receiver's set span, and
//    when no frame is later than 40 ms (less than the counter's 150 ms repeat minus the 100 ms
//    span), every frame of a snapshot is of one cycle: no stale mix (issue 12, finding 1).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "firmware/can/sensor_frames.hpp"
#include "hal/can_port.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace can = windhover::can;
namespace hal = windhover::hal;

namespace {

constexpr std::uint64_t kPeriod_us = 10'000;
constexpr std::uint32_t kUnknownCycle = 0xFFFFFFFFu;  ///< a frame of the fuzzer's own bytes

/// What the harness knows of the last frame a receiver accepted for a slot.
struct SlotRecord {
  std::uint32_t raw_a = 0;
  std::uint32_t raw_b = 0;
  std::uint32_t cycle = kUnknownCycle;
  std::uint64_t rx_us = 0;
};

struct Event {
  hal::CanFrame frame;
  std::uint64_t rx_us = 0;
  std::uint32_t cycle = kUnknownCycle;
  bool corrupted = false;
  bool take = false;
  bool decode = false;
};

std::uint32_t u24(const std::array<std::uint8_t, 8>& d, std::size_t at) {
  return static_cast<std::uint32_t>(d[at]) | (static_cast<std::uint32_t>(d[at + 1]) << 8) |
         (static_cast<std::uint32_t>(d[at + 2]) << 16);
}

template <class Base, std::size_t kSlots>
class Probe : public Base {
 public:
  using Base::Base;
  using typename can::FrameSetReceiver::Snapshot;
  using can::FrameSetReceiver::take_snapshot;
};

using SensorProbe = Probe<can::SensorReceiver, can::kSensorFrameCount>;
using TruthProbe = Probe<can::TruthReceiver, can::kTruthFrameCount>;

/// The receivers take receive times (on_frame(ReceivedFrame)).
template <class R>
constexpr bool kTimed = requires(R r, const hal::ReceivedFrame& f) { r.on_frame(f); };
constexpr bool kTimedApi = kTimed<can::SensorReceiver>;

/// The receivers' longest set span [us] (0 without receive times).
template <class R>
constexpr std::uint64_t set_span_us() {
  if constexpr (requires { R::kDefaultMaxSetSpan_us; }) {
    return R::kDefaultMaxSetSpan_us;
  } else {
    return 0;
  }
}

template <class P, std::size_t kSlots>
struct Side {
  P rx;
  std::size_t first;                        ///< kFrameSpecs index of slot 0
  std::array<SlotRecord, kSlots> records{};
  std::array<SlotRecord, kSlots> pending{};  ///< records when the pending snapshot closed
  bool has_pending = false;
  std::uint32_t fed = 0;

  Side(std::uint8_t max_delta, std::size_t first_index) : rx(max_delta), first(first_index) {}

  [[nodiscard]] std::uint32_t counted() const {
    const can::RxCounters& c = rx.counters();
    return c.ok + c.bad_crc + c.repeated + c.wrong_sequence + c.bad_dlc + c.malformed +
           c.unknown_id;
  }

  void feed(const Event& e, bool timed) {
    const std::uint32_t snapshots_before = rx.counters().snapshots;
    can::RxStatus st;
    if constexpr (kTimed<P>) {
      if (timed) {
        st = rx.on_frame(hal::ReceivedFrame{e.frame, e.rx_us});
      } else {
        st = rx.on_frame(e.frame);
      }
    } else {
      (void)timed;
      st = rx.on_frame(e.frame);
    }
    ++fed;
    FUZZ_CHECK(counted() == fed);
    const std::size_t idx = can::frame_index(e.frame.id);
    const bool mine = !e.frame.extended && !e.frame.remote && !e.frame.error && idx >= first &&
                      idx < first + kSlots;
    if (!mine) FUZZ_CHECK(st == can::RxStatus::kUnknownId);
    if (can::accepted(st)) {
      FUZZ_CHECK(mine && !e.corrupted);
      SlotRecord& r = records[idx - first];
      r.raw_a = u24(e.frame.data, 2);
      r.raw_b = u24(e.frame.data, 5);
      r.cycle = e.cycle;
      r.rx_us = e.rx_us;
    }
    if (rx.counters().snapshots != snapshots_before) {
      FUZZ_CHECK(rx.counters().snapshots == snapshots_before + 1);
      FUZZ_CHECK(can::accepted(st) && idx == first + kSlots - 1);  // only the closing frame
      pending = records;
      has_pending = true;
    }
  }

  /// Takes the raw snapshot and checks it against the records of its closing.
  void take_and_check(bool timed, bool small_delays, std::uint64_t span_us) {
    typename P::Snapshot snap;
    const bool got = rx.take_snapshot(snap);
    FUZZ_CHECK(got == has_pending);
    if (!got) return;
    has_pending = false;
    check(snap.raw_a, snap.raw_b, snap.counter, timed, small_delays, span_us);
  }

  void check(const std::array<std::uint32_t, can::FrameSetReceiver::kMaxFrames>& raw_a,
             const std::array<std::uint32_t, can::FrameSetReceiver::kMaxFrames>& raw_b,
             std::uint8_t counter, bool timed, bool small_delays, std::uint64_t span_us) const {
    std::uint64_t lo = ~std::uint64_t{0};
    std::uint64_t hi = 0;
    bool all_known = true;
    for (std::size_t i = 0; i < kSlots; ++i) {
      FUZZ_CHECK(raw_a[i] == pending[i].raw_a && raw_b[i] == pending[i].raw_b);
      lo = std::min(lo, pending[i].rx_us);
      hi = std::max(hi, pending[i].rx_us);
      all_known = all_known && pending[i].cycle != kUnknownCycle;
    }
    if (!timed || !kTimedApi) return;
    FUZZ_CHECK(hi - lo <= span_us);
    if (!small_delays || !all_known) return;
    for (std::size_t i = 0; i < kSlots; ++i) FUZZ_CHECK(pending[i].cycle == pending[0].cycle);
    FUZZ_CHECK(counter == pending[0].cycle % can::AliveCounter::kModulus);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  windhover::fuzz::Bytes in(data, size);
  const std::uint8_t mode = in.u8();
  const auto max_delta = static_cast<std::uint8_t>(1 + (mode & 0x0Fu) % 14);
  const bool timed = (mode & 0x10u) == 0;
  const bool small_delays = (mode & 0x20u) == 0;
  const std::uint64_t max_delay_us = small_delays ? 40'000 : 255'000;

  std::vector<Event> events;
  std::uint32_t cycle = 0;
  while (!in.empty() && events.size() < 4096) {
    const std::uint8_t what = in.u8();
    const std::uint8_t delay = in.u8();
    const std::uint8_t how = in.u8();
    cycle += what >> 4;
    Event e;
    const std::size_t kind = what & 0x0Fu;
    const std::uint64_t sent_us = cycle * kPeriod_us + kind * 100u;
    e.rx_us = sent_us + std::min<std::uint64_t>(delay * 1000u, max_delay_us);
    e.take = (how & 0x80u) != 0;
    e.decode = (how & 0x40u) != 0;
    if (kind < can::kFrameCount) {
      // A frame the sender sent: cycle n carries counter n mod 15 and the value n.
      const std::uint32_t v = cycle & 0xFFFFFFu;
      e.frame = can::make_e2e_frame(can::kFrameSpecs[kind].id,
                                    can::AliveCounter(static_cast<std::uint8_t>(cycle % 15u)), v,
                                    v, (how & 0x02u) != 0, (how & 0x04u) != 0);
      e.cycle = cycle;
      if ((how & 0x01u) != 0) {
        const std::uint8_t bit = in.u8() & 63u;
        e.frame.data[bit / 8u] = static_cast<std::uint8_t>(e.frame.data[bit / 8u] ^ (1u << (bit % 8u)));
        e.corrupted = true;
      }
    } else {
      // A frame of the fuzzer's own bytes (another node, a bus fault, a forged CRC).
      const std::uint8_t id_sel = in.u8();
      const std::uint8_t flags = in.u8();
      e.frame.id = (id_sel & 0x80u) != 0 ? can::kFrameSpecs[id_sel % can::kFrameCount].id
                                         : 0x0F0u + id_sel;
      e.frame.extended = (flags & 0x01u) != 0;
      e.frame.remote = (flags & 0x02u) != 0;
      e.frame.error = (flags & 0x04u) != 0;
      e.frame.len = static_cast<std::uint8_t>((flags >> 4) <= 8 ? 8 : (flags >> 4) - 8);
      for (auto& b : e.frame.data) b = in.u8();
      const std::size_t idx = can::frame_index(e.frame.id);
      if ((flags & 0x08u) != 0 && idx < can::kFrameCount) {
        e.frame.data[0] = can::e2e_crc(can::kFrameSpecs[idx].id, e.frame.data);
      }
    }
    events.push_back(e);
  }
  // The bus delivers in receive order (equal times in the order sent).
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.rx_us < b.rx_us; });

  const std::uint64_t span_us = set_span_us<can::FrameSetReceiver>();
  Side<SensorProbe, can::kSensorFrameCount> sensor(max_delta, 0);
  Side<TruthProbe, can::kTruthFrameCount> truth(max_delta, can::kSensorFrameCount);
  for (const Event& e : events) {
    sensor.feed(e, timed);
    truth.feed(e, timed);
    if (!e.take) continue;
    if (e.decode) {
      // The decoding take(): the values are the records' decoded.
      can::SensorSample s;
      std::uint16_t clipped = 0;
      const bool got = sensor.rx.take(s, clipped);
      FUZZ_CHECK(got == sensor.has_pending);
      if (got) {
        sensor.has_pending = false;
        for (const auto* v : {&s.pos_m, &s.vel_mps, &s.acc_mps2, &s.att_rad, &s.rate_radps}) {
          for (double x : *v) FUZZ_CHECK(std::isfinite(x));
        }
        FUZZ_CHECK(s.tick == sensor.pending[7].raw_b);
        FUZZ_CHECK(s.pos_m[0] == can::decode_signed24(sensor.pending[0].raw_a,
                                                      can::kFrameSpecs[0].a.scale));
      }
      can::TruthSample t;
      const bool got_t = truth.rx.take(t);
      FUZZ_CHECK(got_t == truth.has_pending);
      if (got_t) {
        truth.has_pending = false;
        FUZZ_CHECK(std::isfinite(t.mass_kg) && std::isfinite(t.dist_mps2[0]));
      }
    } else {
      sensor.take_and_check(timed, small_delays, span_us);
      truth.take_and_check(timed, small_delays, span_us);
    }
  }
  sensor.take_and_check(timed, small_delays, span_us);
  truth.take_and_check(timed, small_delays, span_us);
  return 0;
}
