// DroneCAN multi-frame transfers (firmware/can/transfer.hpp): the CRC against libcanard's
// test vectors and the signature seeds against pydronecan, frame layout against pydronecan's
// frames, encoder refusals, one hand-made case per reassembler outcome, and a seeded
// randomized channel (loss, duplicates, reordering, corruption, outages, two senders) in which
// every frame is counted once and no delivered transfer differs from one that was sent.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <map>
#include <random>
#include <string_view>
#include <tuple>
#include <vector>

#include "firmware/can/dsdl_bits.hpp"
#include "firmware/can/sensor_messages.hpp"
#include "firmware/can/transfer.hpp"
#include "tests/firmware/can/dronecan_reference.hpp"

namespace dc = windhover::can::dronecan;
namespace ref = windhover::can::dronecan::reference;
using windhover::hal::CanFrame;
using O = dc::RxOutcome;

namespace {

std::vector<CanFrame> frames_of(const ref::Vector& v) {
  std::vector<CanFrame> out;
  for (const std::string_view f : v.frames) out.push_back(ref::frame(f));
  return out;
}

std::vector<std::uint8_t> bytes_of(std::span<const std::uint8_t> s) { return {s.begin(), s.end()}; }

using Rx = dc::Reassembler<2, dc::kSensorMaxPayload>;

/// Pushes frames at 100 us spacing from t0; returns the outcomes.
template <class R>
std::vector<O> push_all(R& rx, const std::vector<CanFrame>& frames, std::uint64_t t0 = 1000) {
  std::vector<O> out;
  for (std::size_t i = 0; i < frames.size(); ++i) out.push_back(rx.push(frames[i], t0 + 100 * i));
  return out;
}

std::vector<O> in_progress_then(std::size_t n, O last) {
  std::vector<O> v(n - 1, O::kInProgress);
  v.push_back(last);
  return v;
}

}  // namespace

// ---- CRC -------------------------------------------------------------------------------------

TEST(DroneCanTransferCrc, LibcanardCheckValues) {
  // libcanard tests/test_crc.cpp: CRC-16-CCITT-FALSE of "123" is 0x5BCE, of "123456789" 0x29B1.
  const std::string_view s = "123456789";
  const std::span<const std::uint8_t> all(reinterpret_cast<const std::uint8_t*>(s.data()), 9);
  EXPECT_EQ(dc::crc16_add(dc::kCrc16Init, all.first(3)), 0x5BCE);
  EXPECT_EQ(dc::crc16_add(dc::crc16_add(dc::kCrc16Init, all.first(3)), all.subspan(3)), 0x29B1);
  static_assert(dc::crc16_add(dc::crc16_add(dc::crc16_add(dc::kCrc16Init, '1'), '2'), '3') ==
                0x5BCE);
}

TEST(DroneCanTransferCrc, SignatureSeedsArePydronecansBaseCrc) {
  // pydronecan's load_dsdl: base_crc = crc16_from_bytes(struct.pack("<Q", signature)).
  EXPECT_EQ(dc::transfer_crc_seed(dc::kRawImuType.signature), 0x4E3E);
  EXPECT_EQ(dc::transfer_crc_seed(dc::kFix2Type.signature), 0xC798);
  EXPECT_EQ(dc::transfer_crc_seed(dc::kStaticPressureType.signature), 0xEBF4);
  EXPECT_EQ(dc::transfer_crc_seed(dc::kMagneticFieldStrength2Type.signature), 0xBA25);
}

TEST(DroneCanTransferCrc, TransferCrcsOfThePydronecanTransfers) {
  // The first two bytes of each multi-frame reference transfer, low byte first.
  const std::vector<std::tuple<const ref::Vector*, std::uint64_t, std::uint16_t>> cases{
      {&ref::kRawImu, dc::kRawImuType.signature, 0x7D68},
      {&ref::kRawImuCov3, dc::kRawImuType.signature, 0x1CB0},
      {&ref::kFix2, dc::kFix2Type.signature, 0x4112},
      {&ref::kFix2Ecef, dc::kFix2Type.signature, 0xB517},
      {&ref::kMagCov2, dc::kMagneticFieldStrength2Type.signature, 0x1657}};
  for (const auto& [v, sig, crc] : cases) {
    EXPECT_EQ(dc::transfer_crc(sig, ref::hex_bytes(v->payload)), crc);
    const CanFrame first = ref::frame(v->frames[0]);
    EXPECT_EQ(first.data[0] | (first.data[1] << 8), crc);
  }
}

// ---- Transmit --------------------------------------------------------------------------------

TEST(DroneCanTransferTx, FramesForPayload) {
  EXPECT_EQ(dc::frames_for_payload(0), 1u);
  EXPECT_EQ(dc::frames_for_payload(7), 1u);
  EXPECT_EQ(dc::frames_for_payload(8), 2u);   // CRC + 5, then 3
  EXPECT_EQ(dc::frames_for_payload(12), 2u);  // CRC + 5, then 7
  EXPECT_EQ(dc::frames_for_payload(13), 3u);
  EXPECT_EQ(dc::frames_for_payload(221), 32u);
}

TEST(DroneCanTransferTx, LayoutOfEveryPayloadLength) {
  // Lengths 0..221: frame count, lengths, tails (start, end, toggle from 0, transfer ID) and
  // the byte stream CRC + payload reassembled from the frames.
  const dc::DataTypeSpec type{20000, 0x0123456789ABCDEFull, 221};
  std::array<CanFrame, 32> out{};
  for (std::size_t n = 0; n <= 221; ++n) {
    std::vector<std::uint8_t> payload(n);
    for (std::size_t i = 0; i < n; ++i) payload[i] = static_cast<std::uint8_t>(i * 37 + n);
    dc::TransferId tid(static_cast<std::uint8_t>(n));
    const std::uint8_t t = tid.value();
    const dc::TxResult r = dc::encode_transfer(type, 3, 77, tid, payload, out);
    ASSERT_EQ(r.status, dc::TxStatus::kOk);
    ASSERT_EQ(r.frames, dc::frames_for_payload(n));
    EXPECT_EQ(tid.value(), (t + 1) % 32);
    std::vector<std::uint8_t> stream;
    for (std::size_t f = 0; f < r.frames; ++f) {
      const CanFrame& fr = out[f];
      ASSERT_TRUE(fr.extended);
      ASSERT_EQ(fr.id, dc::message_id(3, 20000, 77));
      if (f + 1 < r.frames) {
        ASSERT_EQ(fr.len, 8);
      }
      const std::uint8_t tail = fr.data[fr.len - 1];
      ASSERT_EQ((tail & 0x80) != 0, f == 0);
      ASSERT_EQ((tail & 0x40) != 0, f + 1 == r.frames);
      ASSERT_EQ((tail & 0x20) != 0, f % 2 == 1);
      ASSERT_EQ(tail & 0x1F, t);
      stream.insert(stream.end(), fr.data.begin(), fr.data.begin() + fr.len - 1);
    }
    if (n <= 7) {
      ASSERT_EQ(stream, payload);
    } else {
      const std::uint16_t crc = dc::transfer_crc(type.signature, payload);
      ASSERT_EQ(stream[0], crc & 0xFF);
      ASSERT_EQ(stream[1], crc >> 8);
      ASSERT_EQ(std::vector<std::uint8_t>(stream.begin() + 2, stream.end()), payload);
    }
  }
}

TEST(DroneCanTransferTx, RefusalsWriteNothing) {
  const std::vector<std::uint8_t> payload(53, 0xAB);
  std::array<CanFrame, 8> out{};
  CanFrame marker;
  marker.id = 0x123;
  out.fill(marker);
  dc::TransferId tid(9);
  auto untouched = [&] {
    for (const CanFrame& f : out) {
      if (!(f == marker)) return false;
    }
    return tid.value() == 9;
  };
  EXPECT_EQ(dc::encode_transfer(dc::kRawImuType, 32, 42, tid, payload, out).status,
            dc::TxStatus::kBadArgument);
  EXPECT_EQ(dc::encode_transfer(dc::kRawImuType, 16, 0, tid, payload, out).status,
            dc::TxStatus::kBadArgument);
  EXPECT_EQ(dc::encode_transfer(dc::kRawImuType, 16, 128, tid, payload, out).status,
            dc::TxStatus::kBadArgument);
  EXPECT_EQ(dc::encode_transfer(dc::kMagneticFieldStrength2Type, 16, 42, tid, payload, out).status,
            dc::TxStatus::kPayloadTooLong);
  EXPECT_EQ(
      dc::encode_transfer(dc::kRawImuType, 16, 42, tid, payload, std::span<CanFrame>(out.data(), 7))
          .status,
      dc::TxStatus::kOutputTooSmall);
  EXPECT_TRUE(untouched());
  const dc::TxResult ok = dc::encode_transfer(dc::kRawImuType, 16, 42, tid, payload, out);
  EXPECT_EQ(ok.status, dc::TxStatus::kOk);
  EXPECT_EQ(ok.frames, 8u);
  EXPECT_EQ(tid.value(), 10);
}

// ---- Receive: one case per outcome -------------------------------------------------------------

class DroneCanReassembler : public ::testing::Test {
 protected:
  Rx rx{dc::kSensorDataTypes};
  std::vector<CanFrame> imu = frames_of(ref::kRawImu);  // 7 frames, tid 3, node 42
  std::uint32_t pushed = 0;

  O push(const CanFrame& f, std::uint64_t t) {
    ++pushed;
    return rx.push(f, t);
  }
  std::vector<O> push(const std::vector<CanFrame>& frames, std::uint64_t t0 = 1000) {
    pushed += static_cast<std::uint32_t>(frames.size());
    return push_all(rx, frames, t0);
  }
  void TearDown() override { EXPECT_EQ(rx.counters().total_frames(), pushed); }
};

TEST_F(DroneCanReassembler, DeliversTheReferenceTransfer) {
  EXPECT_EQ(push(imu), in_progress_then(7, O::kTransferComplete));
  const dc::RxTransfer& t = rx.transfer();
  EXPECT_EQ(t.data_type_id, 1003);
  EXPECT_EQ(t.source_node, 42);
  EXPECT_EQ(t.priority, 16);
  EXPECT_EQ(t.transfer_id, 3);
  EXPECT_EQ(t.first_frame_us, 1000u);
  EXPECT_EQ(t.last_frame_us, 1600u);
  EXPECT_EQ(bytes_of(t.payload), ref::hex_bytes(ref::kRawImu.payload));
  dc::RawImu m;
  ASSERT_TRUE(dc::decode_transfer(t, m));
  EXPECT_EQ(m, ref::raw_imu(false));
  EXPECT_EQ(rx.counters()[O::kTransferComplete], 1u);
  EXPECT_EQ(rx.counters()[O::kInProgress], 6u);
}

TEST_F(DroneCanReassembler, TakesFramesAsACanPortHandsThemOver) {
  std::vector<O> got;
  for (std::size_t i = 0; i < imu.size(); ++i) {
    ++pushed;
    got.push_back(rx.push(windhover::hal::ReceivedFrame{imu[i], 5000 + 10 * i}));
  }
  EXPECT_EQ(got, in_progress_then(7, O::kTransferComplete));
  EXPECT_EQ(rx.transfer().first_frame_us, 5000u);
  EXPECT_EQ(rx.transfer().last_frame_us, 5060u);
}

TEST_F(DroneCanReassembler, SingleFrameTransfers) {
  const CanFrame baro = ref::frame(ref::kStaticPressure.frames[0]);
  EXPECT_EQ(push(baro, 10), O::kTransferComplete);
  EXPECT_EQ(bytes_of(rx.transfer().payload), ref::hex_bytes(ref::kStaticPressure.payload));
  dc::StaticPressure p;
  ASSERT_TRUE(dc::decode_transfer(rx.transfer(), p));
  EXPECT_EQ(p, ref::static_pressure());
  dc::RawImu wrong_type;
  EXPECT_FALSE(dc::decode_transfer(rx.transfer(), wrong_type));
  // The same transfer again is a repeat; the next transfer ID is new.
  EXPECT_EQ(push(baro, 20), O::kUnexpectedTid);
  CanFrame next = baro;
  next.data[6] = 0xC8;  // tid 8
  EXPECT_EQ(push(next, 30), O::kTransferComplete);
  EXPECT_EQ(rx.counters()[O::kUnexpectedTid], 1u);
}

TEST_F(DroneCanReassembler, NotDroneCanFrames) {
  CanFrame f = imu[0];
  f.extended = false;
  EXPECT_EQ(push(f, 0), O::kNotDroneCan);
  f = imu[0];
  f.remote = true;
  EXPECT_EQ(push(f, 0), O::kNotDroneCan);
  f = imu[0];
  f.error = true;
  EXPECT_EQ(push(f, 0), O::kNotDroneCan);
  f = imu[0];
  f.len = 0;
  EXPECT_EQ(push(f, 0), O::kNotDroneCan);
  f.len = 9;
  EXPECT_EQ(push(f, 0), O::kNotDroneCan);
  EXPECT_EQ(rx.counters()[O::kNotDroneCan], 5u);
  EXPECT_EQ(rx.sessions_in_use(), 0u);
}

TEST_F(DroneCanReassembler, ServiceAnonymousAndUnwantedFrames) {
  CanFrame f = imu[0];
  f.id |= 0x80u;
  EXPECT_EQ(push(f, 0), O::kServiceFrame);
  f = imu[0];
  f.id &= ~0x7Fu;
  EXPECT_EQ(push(f, 0), O::kAnonymous);
  f = imu[0];
  f.id = dc::message_id(16, dc::kNodeStatusTypeId, 42);
  EXPECT_EQ(push(f, 0), O::kNotWanted);
  EXPECT_EQ(rx.sessions_in_use(), 0u);
}

TEST_F(DroneCanReassembler, MissedStart) {
  EXPECT_EQ(push(imu[1], 0), O::kMissedStart);
  EXPECT_EQ(push(imu[6], 0), O::kMissedStart);
  // A start frame afterwards is fine.
  EXPECT_EQ(push(imu), in_progress_then(7, O::kTransferComplete));
  EXPECT_EQ(rx.counters()[O::kMissedStart], 2u);
}

TEST_F(DroneCanReassembler, LostFrameIsAWrongToggleAndDropsTheTransfer) {
  std::vector<CanFrame> lost = imu;
  lost.erase(lost.begin() + 3);
  const std::vector<O> got = push(lost);
  EXPECT_EQ(got, (std::vector<O>{O::kInProgress, O::kInProgress, O::kInProgress, O::kWrongToggle,
                                 O::kMissedStart, O::kMissedStart}));
  EXPECT_EQ(rx.counters().dropped_by_error, 1u);
  EXPECT_EQ(rx.counters()[O::kTransferComplete], 0u);
}

TEST_F(DroneCanReassembler, ReorderedFramesDropTheTransfer) {
  std::vector<CanFrame> swapped = imu;
  std::swap(swapped[2], swapped[3]);
  const std::vector<O> got = push(swapped);
  EXPECT_EQ(got[2], O::kWrongToggle);
  EXPECT_EQ(rx.counters()[O::kTransferComplete], 0u);
}

TEST_F(DroneCanReassembler, DuplicateFramesAreIgnored) {
  std::vector<CanFrame> dup = imu;
  dup.insert(dup.begin() + 4, imu[3]);
  dup.insert(dup.begin() + 1, imu[0]);
  const std::vector<O> got = push(dup);
  EXPECT_EQ(got[1], O::kDuplicateFrame);
  EXPECT_EQ(got[5], O::kDuplicateFrame);
  EXPECT_EQ(got.back(), O::kTransferComplete);
  EXPECT_EQ(bytes_of(rx.transfer().payload), ref::hex_bytes(ref::kRawImu.payload));
  EXPECT_EQ(rx.counters()[O::kDuplicateFrame], 2u);
}

TEST_F(DroneCanReassembler, UnexpectedTransferIdInTheMiddle) {
  CanFrame other = imu[2];
  other.data[7] = static_cast<std::uint8_t>((other.data[7] & 0xE0u) | 4u);  // tid 4
  std::vector<CanFrame> s = imu;
  s.insert(s.begin() + 3, other);
  const std::vector<O> got = push(s);
  EXPECT_EQ(got[3], O::kUnexpectedTid);
  EXPECT_EQ(got.back(), O::kTransferComplete);  // the transfer in progress is not disturbed
}

TEST_F(DroneCanReassembler, RepeatedTransferIsNotDeliveredTwiceUntilTheTimeout) {
  EXPECT_EQ(push(imu, 1000).back(), O::kTransferComplete);
  const std::vector<O> again = push(imu, 5000);
  EXPECT_EQ(again[0], O::kUnexpectedTid);
  for (std::size_t i = 1; i < again.size(); ++i) EXPECT_EQ(again[i], O::kMissedStart);
  // More than 2 s after the last start the session has forgotten it.
  EXPECT_EQ(push(imu, 1000 + dc::kTransferTimeoutUs + 1).back(), O::kTransferComplete);
  EXPECT_EQ(rx.counters()[O::kTransferComplete], 2u);
}

TEST_F(DroneCanReassembler, AStaleStartFrameDoesNotCostTheTransferInProgress) {
  // Transfer tid 3 delivered, tid 4 in progress, then tid 3's start frame again (late).
  EXPECT_EQ(push(imu, 1000).back(), O::kTransferComplete);
  const std::vector<CanFrame> next = frames_of(ref::kRawImuCov3);  // tid 4, 8 frames
  EXPECT_EQ(push(next[0], 3000), O::kInProgress);
  EXPECT_EQ(push(next[1], 3100), O::kInProgress);
  EXPECT_EQ(push(imu[0], 3200), O::kUnexpectedTid);
  std::vector<O> rest;
  for (std::size_t i = 2; i < next.size(); ++i) rest.push_back(push(next[i], 3300 + 100 * i));
  EXPECT_EQ(rest.back(), O::kTransferComplete);
  EXPECT_EQ(rx.transfer().transfer_id, 4);
  EXPECT_EQ(rx.counters().dropped_by_restart, 0u);
}

TEST_F(DroneCanReassembler, CorruptedPayloadIsACrcMismatch) {
  for (std::size_t frame = 0; frame < imu.size(); ++frame) {
    for (std::size_t byte = 0; byte + 1 < imu[frame].len; ++byte) {
      std::vector<CanFrame> bad = imu;
      bad[frame].data[byte] ^= 0x10u;
      Rx fresh{dc::kSensorDataTypes};
      const std::vector<O> got = push_all(fresh, bad);
      EXPECT_EQ(got.back(), O::kCrcMismatch) << frame << ":" << byte;
      EXPECT_EQ(fresh.counters()[O::kTransferComplete], 0u);
    }
  }
  // After a mismatch the same transfer ID may be sent again and is delivered.
  std::vector<CanFrame> bad = imu;
  bad[2].data[0] ^= 1u;
  EXPECT_EQ(push(bad).back(), O::kCrcMismatch);
  EXPECT_EQ(push(imu, 9000).back(), O::kTransferComplete);
}

TEST_F(DroneCanReassembler, OverlongPayloads) {
  // RawIMU accepted up to 47 bytes only: the 53-byte transfer is refused at its last frame.
  const std::array<dc::DataTypeSpec, 2> specs{
      dc::DataTypeSpec{1003, dc::kRawImuType.signature, 47},
      dc::DataTypeSpec{1028, dc::kStaticPressureType.signature, 5}};
  dc::Reassembler<1, dc::kSensorMaxPayload> small(specs);
  const std::vector<O> got = push_all(small, frames_of(ref::kRawImuCov3));
  EXPECT_EQ(got, in_progress_then(8, O::kPayloadTooLong));
  EXPECT_EQ(small.counters().dropped_by_error, 1u);
  // A single frame longer than the type allows.
  EXPECT_EQ(small.push(ref::frame(ref::kStaticPressure.frames[0]), 0), O::kPayloadTooLong);
  // The buffer bounds a type whose maximum is larger: 8 sessions of 47 bytes.
  dc::Reassembler<1, 47> tiny(dc::kSensorDataTypes);
  EXPECT_EQ(push_all(tiny, frames_of(ref::kRawImuCov3)).back(), O::kPayloadTooLong);
  EXPECT_EQ(push_all(tiny, frames_of(ref::kRawImu), 9000).back(), O::kTransferComplete);
}

TEST_F(DroneCanReassembler, SessionTimeout) {
  EXPECT_EQ(push(imu[0], 1000), O::kInProgress);
  EXPECT_EQ(push(imu[1], 1000 + dc::kTransferTimeoutUs), O::kInProgress);  // exactly 2 s: alive
  EXPECT_EQ(push(imu[2], 1001 + dc::kTransferTimeoutUs), O::kTimedOut);
  EXPECT_EQ(push(imu[3], 1002 + dc::kTransferTimeoutUs), O::kMissedStart);
  EXPECT_EQ(rx.counters().dropped_by_timeout, 1u);
  // A receive time that goes back counts as timed out too.
  EXPECT_EQ(push(imu[0], 50'000'000), O::kInProgress);
  EXPECT_EQ(push(imu[1], 49'000'000), O::kTimedOut);
  EXPECT_EQ(rx.counters()[O::kTimedOut], 2u);
}

TEST_F(DroneCanReassembler, MalformedFrames) {
  CanFrame short_start = imu[0];
  short_start.len = 7;
  short_start.data[6] = imu[0].data[7];
  EXPECT_EQ(push(short_start, 0), O::kMalformed);
  EXPECT_EQ(rx.sessions_in_use(), 0u);  // a bad start frame changes no session
  EXPECT_EQ(push(imu[0], 10), O::kInProgress);
  CanFrame short_middle = imu[1];
  short_middle.len = 7;
  short_middle.data[6] = imu[1].data[7];
  EXPECT_EQ(push(short_middle, 20), O::kMalformed);
  EXPECT_EQ(rx.counters().dropped_by_error, 1u);
  // An end frame without payload.
  std::vector<CanFrame> s(imu.begin(), imu.begin() + 6);
  CanFrame empty_end = imu[6];
  empty_end.len = 1;
  empty_end.data[0] = imu[6].data[imu[6].len - 1];
  s.push_back(empty_end);
  EXPECT_EQ(push(s, 100).back(), O::kMalformed);
  EXPECT_EQ(rx.counters()[O::kMalformed], 3u);
}

TEST_F(DroneCanReassembler, StartFramesWithToggleSet) {
  CanFrame start = imu[0];
  start.data[7] |= 0x20u;
  EXPECT_EQ(push(start, 0), O::kWrongToggle);
  CanFrame single = ref::frame(ref::kStaticPressure.frames[0]);
  single.data[6] |= 0x20u;
  EXPECT_EQ(push(single, 0), O::kWrongToggle);
  EXPECT_EQ(rx.sessions_in_use(), 0u);
}

TEST_F(DroneCanReassembler, NewStartFrameRestarts) {
  std::vector<CanFrame> next = frames_of(ref::kRawImuCov3);  // tid 4
  std::vector<CanFrame> s(imu.begin(), imu.begin() + 3);
  s.insert(s.end(), next.begin(), next.end());
  const std::vector<O> got = push(s);
  EXPECT_EQ(got.back(), O::kTransferComplete);
  EXPECT_EQ(rx.transfer().transfer_id, 4);
  EXPECT_EQ(rx.counters().dropped_by_restart, 1u);
}

TEST_F(DroneCanReassembler, InterleavedSourcesAndTypes) {
  // Node 42's RawIMU interleaved with node 43's copy of it and a Fix2 of node 42.
  std::vector<CanFrame> b = imu;
  for (CanFrame& f : b) f.id = (f.id & ~0x7Fu) | 43u;
  const std::vector<CanFrame> g = frames_of(ref::kFix2);
  dc::Reassembler<3, dc::kSensorMaxPayload> three(dc::kSensorDataTypes);
  int complete = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    if (i < imu.size()) complete += three.push(imu[i], i) == O::kTransferComplete;
    if (i < b.size()) complete += three.push(b[i], i) == O::kTransferComplete;
    complete += three.push(g[i], i) == O::kTransferComplete;
  }
  EXPECT_EQ(complete, 3);
  EXPECT_EQ(three.counters()[O::kInProgress], 6u + 6u + 7u);
  // The same with two sessions: the third key finds none busy-free.
  const std::vector<O> first = push(imu);
  EXPECT_EQ(first.back(), O::kTransferComplete);
  EXPECT_EQ(push(g[0], 2000), O::kInProgress);  // second session
  EXPECT_EQ(push(b[0], 2100), O::kNoSession);   // both taken, neither timed out
  EXPECT_EQ(push(b[0], 2000 + dc::kTransferTimeoutUs + 1), O::kInProgress);  // evicts one
  EXPECT_EQ(rx.counters()[O::kNoSession], 1u);
}

// ---- Receive: a seeded randomized channel -------------------------------------------------------

namespace {

struct Sent {
  std::uint16_t type;
  std::uint8_t node;
  std::uint8_t tid;
  std::vector<std::uint8_t> payload;
  std::size_t serial;
};

/// One sender: its messages, cut into frames, one frame at a time.
struct Sender {
  std::uint8_t node;
  std::array<dc::TransferId, 4> tids{};
  std::vector<CanFrame> queue;
  std::size_t next = 0;
};

std::vector<std::uint8_t> random_payload(std::mt19937_64& rng, int kind) {
  // Valid messages of each type at a random array length, random contents.
  auto f16 = [&] { return dc::float16_to_float(static_cast<std::uint16_t>(rng() & 0x7BFFu)); };
  auto f32 = [&] {
    return static_cast<float>(static_cast<double>(rng() % 2000001) * 1e-3 - 1000.0);
  };
  std::array<std::uint8_t, dc::kSensorMaxPayload> buf{};
  dc::PayloadResult r;
  switch (kind) {
    case 0: {
      dc::RawImu m;
      m.timestamp_usec = rng() & dc::kTimestampMask;
      m.integration_interval_s = f32();
      for (float& x : m.rate_gyro_latest_radps) x = f16();
      for (float& x : m.rate_gyro_integral_rad) x = f32();
      m.covariance.len = static_cast<std::uint8_t>(rng() % 37);
      for (std::size_t i = 0; i < m.covariance.len; ++i) m.covariance.data[i] = f16();
      r = dc::encode_payload(m, buf);
      break;
    }
    case 1: {
      dc::Fix2 m = ref::fix2(rng() % 2 == 0);
      m.latitude_deg_1e8 = static_cast<std::int64_t>(rng() % 18000000000ull) - 9000000000;
      m.covariance.len = static_cast<std::uint8_t>(rng() % 37);
      for (std::size_t i = 0; i < m.covariance.len; ++i) m.covariance.data[i] = f16();
      r = dc::encode_payload(m, buf);
      break;
    }
    case 2:
      r = dc::encode_payload(dc::StaticPressure{f32(), f16()}, buf);
      break;
    default: {
      dc::MagneticFieldStrength2 m;
      m.sensor_id = static_cast<std::uint8_t>(rng());
      for (float& x : m.magnetic_field_ga) x = f16();
      m.covariance.len = static_cast<std::uint8_t>(rng() % 10);
      for (std::size_t i = 0; i < m.covariance.len; ++i) m.covariance.data[i] = f16();
      r = dc::encode_payload(m, buf);
      break;
    }
  }
  EXPECT_EQ(r.status, dc::MsgStatus::kOk);
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(r.bytes)};
}

struct ChannelResult {
  std::size_t sent = 0;
  std::size_t delivered = 0;
  std::size_t wrong = 0;
  std::size_t twice = 0;
  std::uint32_t pushed = 0;
  dc::RxCounters counters;
};

/// p_* are per-frame probabilities of the impairments; outages skip 2.5 s of bus time.
ChannelResult run_channel(std::uint64_t seed, std::size_t transfers, double p_loss, double p_dup,
                          double p_swap, double p_flip, double p_outage) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::array<Sender, 2> senders{Sender{10, {}, {}, 0}, Sender{11, {}, {}, 0}};
  std::map<std::tuple<std::uint16_t, std::uint8_t, std::uint8_t>, Sent> latest;
  std::vector<bool> seen;
  dc::Reassembler<8, dc::kSensorMaxPayload> rx(dc::kSensorDataTypes);
  ChannelResult res;
  std::uint64_t now = 0;
  std::vector<CanFrame> held;  // a frame held back to be swapped with the next one

  auto deliver = [&](const CanFrame& f) {
    now += 130;  // about one 8-byte extended frame at 1 Mbit/s
    ++res.pushed;
    if (rx.push(f, now) != O::kTransferComplete) return;
    const dc::RxTransfer& t = rx.transfer();
    const auto it = latest.find({t.data_type_id, t.source_node, t.transfer_id});
    if (it == latest.end() || bytes_of(t.payload) != it->second.payload) {
      ++res.wrong;
      return;
    }
    ++res.delivered;
    if (seen[it->second.serial]) ++res.twice;
    seen[it->second.serial] = true;
  };

  while (res.sent < transfers || !senders[0].queue.empty() || !senders[1].queue.empty()) {
    Sender& s = senders[rng() % 2];
    if (s.next == s.queue.size()) {
      s.queue.clear();
      s.next = 0;
      if (res.sent >= transfers) continue;
      const int kind = static_cast<int>(rng() % 4);
      const dc::DataTypeSpec& spec = dc::kSensorDataTypes[static_cast<std::size_t>(kind)];
      Sent sent{spec.id, s.node, s.tids[static_cast<std::size_t>(kind)].value(),
                random_payload(rng, kind), res.sent++};
      std::array<CanFrame, 32> frames{};
      const dc::TxResult tx = dc::encode_transfer(
          spec, 16, s.node, s.tids[static_cast<std::size_t>(kind)], sent.payload, frames);
      EXPECT_EQ(tx.status, dc::TxStatus::kOk);
      s.queue.assign(frames.begin(), frames.begin() + static_cast<std::ptrdiff_t>(tx.frames));
      latest[{sent.type, sent.node, sent.tid}] = sent;
      seen.push_back(false);
    }
    CanFrame f = s.queue[s.next++];
    if (u(rng) < p_outage) now += 2'500'000;
    if (u(rng) < p_loss) continue;
    // Corruption the controller's CRC-15 would have caught is not modelled; what is: wrong
    // data bytes inside a multi-frame transfer, the transfer CRC's job. (A single-frame
    // transfer has no transfer CRC; it relies on CAN's.)
    const std::uint8_t tail = f.data[f.len - 1u];
    if ((tail & 0xC0u) != 0xC0u && u(rng) < p_flip) {
      f.data[rng() % (f.len - 1u)] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    }
    const bool dup = u(rng) < p_dup;
    if (held.empty() && u(rng) < p_swap) {
      held.push_back(f);
      continue;
    }
    deliver(f);
    if (dup) deliver(f);
    for (const CanFrame& h : held) deliver(h);
    held.clear();
  }
  for (const CanFrame& h : held) deliver(h);
  res.counters = rx.counters();
  return res;
}

void print(const char* name, const ChannelResult& r) {
  static constexpr std::array<const char*, dc::kRxOutcomeCount> kNames{
      "transfer_complete", "in_progress", "not_dronecan",     "service_frame", "anonymous",
      "not_wanted",        "no_session",  "missed_start",     "wrong_toggle",  "duplicate_frame",
      "unexpected_tid",    "malformed",   "payload_too_long", "crc_mismatch",  "timed_out"};
  std::printf("%s: %zu transfers sent, %zu delivered, %zu wrong, %zu twice; frames %u:", name,
              r.sent, r.delivered, r.wrong, r.twice, r.pushed);
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (r.counters.frames[i] != 0) std::printf(" %s %u", kNames[i], r.counters.frames[i]);
  }
  std::printf("; dropped restart %u timeout %u error %u\n", r.counters.dropped_by_restart,
              r.counters.dropped_by_timeout, r.counters.dropped_by_error);
}

}  // namespace

TEST(DroneCanReassemblerRandom, CleanChannelDeliversEverything) {
  const ChannelResult r = run_channel(1, 3000, 0, 0, 0, 0, 0);
  print("clean", r);
  EXPECT_EQ(r.delivered, r.sent);
  EXPECT_EQ(r.wrong, 0u);
  EXPECT_EQ(r.twice, 0u);
  EXPECT_EQ(r.counters.total_frames(), r.pushed);
  EXPECT_EQ(r.counters[O::kTransferComplete] + r.counters[O::kInProgress], r.pushed);
}

TEST(DroneCanReassemblerRandom, ImpairedChannelNeverDeliversAWrongOrRepeatedTransfer) {
  // Seeded; prints the seed's outcome table. The seeds are fixed, the check is for each.
  for (const std::uint64_t seed : {2u, 3u, 4u, 5u, 6u}) {
    const ChannelResult r = run_channel(seed, 4000, 0.03, 0.03, 0.03, 0.01, 0.0005);
    std::printf("seed %llu ", static_cast<unsigned long long>(seed));
    print("impaired", r);
    EXPECT_EQ(r.wrong, 0u) << "seed " << seed;
    EXPECT_EQ(r.twice, 0u) << "seed " << seed;
    EXPECT_EQ(r.counters.total_frames(), r.pushed) << "seed " << seed;
    // Every impairment showed up as its outcome, and most transfers still arrived.
    for (const O o : {O::kWrongToggle, O::kDuplicateFrame, O::kMissedStart, O::kCrcMismatch,
                      O::kUnexpectedTid, O::kTimedOut}) {
      EXPECT_GT(r.counters[o], 0u) << "seed " << seed << " outcome " << static_cast<int>(o);
    }
    EXPECT_GT(r.delivered, r.sent / 2) << "seed " << seed;
  }
}
