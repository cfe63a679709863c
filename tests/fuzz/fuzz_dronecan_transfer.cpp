// libFuzzer target: the DroneCAN multi-frame reassembler (firmware/can/transfer.hpp) fed by a
// simulated bus.
//
// Input: byte 0 picks the mode (bit 0: the fuzzer may also inject frames of its own bytes),
// bytes 1..4 seed the payload generator. Then one operation per byte: start a genuine transfer
// (type and sender from the byte, payload of a valid length and random bytes, encoded by
// encode_transfer into a FIFO of pending frames); deliver the next pending frame, dropped,
// duplicated, swapped with the one after it, or with one data bit flipped (at most 3 per
// transfer, only inside multi-frame transfers); advance the receive clock (also past the 2 s
// timeout); inject a frame of the fuzzer's bytes; flush the FIFO.
//
// Properties:
//  - every frame pushed lands in exactly one outcome counter;
//  - a delivered transfer is of an accepted type, from a node 1..127, no longer than its
//    type allows; a single-frame one is the data of the frame that completed it; a
//    multi-frame one carries the CRC of the start frame the reassembler accepted for it;
//  - without injected frames: a delivered transfer is the one its last frame was sent with,
//    delivered once, unless two or more frames were dropped from it (or from the two
//    transfers whose start and end were joined): then a transfer CRC collision is possible
//    (CRC-16 is no proof against a spliced payload) and such a delivery is tolerated, not
//    required;
//  - the three sessions never hold more than three keys.
#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <random>
#include <vector>

#include "firmware/can/sensor_messages.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace dc = windhover::can::dronecan;
using windhover::hal::CanFrame;

namespace {

struct Sent {
  std::vector<std::uint8_t> payload;
  unsigned dropped = 0;
  unsigned flips = 0;
  bool delivered = false;
};

struct Pending {
  CanFrame frame;
  std::size_t serial;
};

std::size_t random_length(std::mt19937& rng, std::size_t type_index) {
  switch (type_index) {
    case 0:
      return dc::kRawImuFixedBytes + 2u * (rng() % 37u);
    case 1:
      return dc::kFix2MinPayload + (rng() % (dc::kFix2MaxPayload - dc::kFix2MinPayload + 1u));
    case 2:
      return dc::kStaticPressurePayload;
    default:
      return dc::kMagFixedBytes + 2u * (rng() % 10u);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  windhover::fuzz::Bytes in(data, size);
  const bool inject = (in.u8() & 1u) != 0;
  std::mt19937 rng(in.u32());

  dc::Reassembler<3, dc::kSensorMaxPayload> rx(dc::kSensorDataTypes);
  std::array<std::array<dc::TransferId, 4>, 2> tids{};
  std::vector<Sent> sent;
  std::map<std::pair<std::uint16_t, std::uint8_t>, std::uint16_t> start_crc;
  std::map<std::pair<std::uint16_t, std::uint8_t>, std::size_t> start_serial;
  std::deque<Pending> pending;
  std::uint64_t now_us = 0;
  std::uint32_t pushes = 0;

  // serial: the sent transfer the frame belongs to (genuine frames only).
  auto push = [&](const CanFrame& f, bool genuine, std::size_t serial) {
    now_us += 100;
    ++pushes;
    const dc::RxOutcome o = rx.push(f, now_us);
    FUZZ_CHECK(rx.counters().total_frames() == pushes);
    FUZZ_CHECK(rx.sessions_in_use() <= 3);
    const auto type = static_cast<std::uint16_t>((f.id >> 8) & 0xFFFFu);
    const auto source = static_cast<std::uint8_t>(f.id & 0x7Fu);
    const std::uint8_t tail = f.len >= 1 && f.len <= 8 ? f.data[f.len - 1u] : 0;
    if (o == dc::RxOutcome::kInProgress && (tail & dc::kTailStart) != 0) {
      start_crc[std::pair(type, source)] = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
      start_serial[std::pair(type, source)] = serial;
    }
    if (o != dc::RxOutcome::kTransferComplete) return;
    const dc::RxTransfer& t = rx.transfer();
    const dc::DataTypeSpec* spec = nullptr;
    for (const dc::DataTypeSpec& s : dc::kSensorDataTypes) {
      if (s.id == t.data_type_id) spec = &s;
    }
    FUZZ_CHECK(spec != nullptr);
    FUZZ_CHECK(t.data_type_id == type && t.source_node == source);
    FUZZ_CHECK(t.source_node >= 1 && t.source_node <= 127);
    FUZZ_CHECK(t.payload.size() <= spec->max_payload);
    FUZZ_CHECK(t.transfer_id == (tail & 0x1Fu));
    if ((tail & dc::kTailStart) != 0) {
      FUZZ_CHECK(t.payload.size() + 1u == f.len);
      for (std::size_t i = 0; i < t.payload.size(); ++i) FUZZ_CHECK(t.payload[i] == f.data[i]);
    } else {
      FUZZ_CHECK(dc::transfer_crc(spec->signature, t.payload) ==
                 start_crc[std::pair(type, source)]);
    }
    if (inject) return;
    FUZZ_CHECK(genuine);
    Sent& s = sent[serial];
    const bool same = std::vector<std::uint8_t>(t.payload.begin(), t.payload.end()) == s.payload;
    if (!same) {
      // Only a splice the CRC missed: two or more frames lost from the transfer, or from the
      // two whose start and end frames were joined.
      FUZZ_CHECK((tail & dc::kTailStart) == 0);
      const std::size_t first = start_serial[std::pair(type, source)];
      FUZZ_CHECK(s.dropped + (first != serial ? sent[first].dropped : 0u) >= 2);
    } else {
      FUZZ_CHECK(!s.delivered);
      s.delivered = true;
    }
  };

  auto deliver_next = [&](std::uint8_t how) {
    if (pending.empty()) return;
    Pending p = pending.front();
    pending.pop_front();
    Sent& s = sent[p.serial];
    if ((how & 1u) != 0) {
      ++s.dropped;
      return;
    }
    const std::uint8_t tail = p.frame.data[p.frame.len - 1u];
    if ((how & 4u) != 0 && (tail & 0xC0u) != 0xC0u && p.frame.len > 1 && s.flips < 3) {
      p.frame.data[(how >> 4) % (p.frame.len - 1u)] ^=
          static_cast<std::uint8_t>(1u << ((how >> 1) & 7u));
      ++s.flips;
    }
    if ((how & 8u) != 0 && !pending.empty()) {
      const Pending next = pending.front();
      pending.pop_front();
      push(next.frame, true, next.serial);
    }
    push(p.frame, true, p.serial);
    if ((how & 2u) != 0) push(p.frame, true, p.serial);
  };

  while (!in.empty()) {
    const std::uint8_t op = in.u8();
    switch (op & 7u) {
      case 0:
      case 1: {
        const std::size_t type_index = (op >> 3) % 4u;
        const std::size_t sender = (op >> 5) & 1u;
        const dc::DataTypeSpec& spec = dc::kSensorDataTypes[type_index];
        Sent s;
        s.payload.resize(random_length(rng, type_index));
        for (std::uint8_t& b : s.payload) b = static_cast<std::uint8_t>(rng());
        const auto node = static_cast<std::uint8_t>(10u + sender);
        dc::TransferId& tid = tids[sender][type_index];
        std::array<CanFrame, 32> frames{};
        const dc::TxResult tx = dc::encode_transfer(spec, 16, node, tid, s.payload, frames);
        FUZZ_CHECK(tx.status == dc::TxStatus::kOk);
        FUZZ_CHECK(tx.frames == dc::frames_for_payload(s.payload.size()));
        sent.push_back(s);
        for (std::size_t i = 0; i < tx.frames; ++i)
          pending.push_back({frames[i], sent.size() - 1u});
        break;
      }
      case 2:
      case 3:
        deliver_next(in.u8());
        break;
      case 4:
        now_us += static_cast<std::uint64_t>(in.u8()) * 1000u;
        break;
      case 5:
        now_us += dc::kTransferTimeoutUs + 100'000u;
        break;
      case 6: {
        if (!inject) break;
        CanFrame f;
        const std::uint8_t which = in.u8();
        f.id = dc::message_id(static_cast<std::uint8_t>(in.u8() & 0x1Fu),
                              dc::kSensorDataTypes[which % 4u].id,
                              static_cast<std::uint8_t>(in.u8() & 0x7Fu));
        if ((which & 0x10u) != 0) f.id |= 0x80u;  // a service frame now and then
        const std::uint8_t flags = in.u8();
        f.extended = (flags & 1u) == 0;
        f.remote = (flags & 2u) != 0;
        f.error = (flags & 4u) != 0;
        f.len = static_cast<std::uint8_t>(in.u8() % 10u);  // 9 is not a CAN length
        for (auto& b : f.data) b = in.u8();
        push(f, false, 0);
        break;
      }
      default:
        while (!pending.empty()) deliver_next(0);
        break;
    }
  }
  while (!pending.empty()) deliver_next(0);
  return 0;
}
