// DroneCAN RawCommand / NodeStatus encoding against the can-facts.md vectors (checked there
// against libcanard), int14 packing over the whole range, and decoder rejections.
#include "firmware/can/dronecan.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

namespace dc = windhover::can::dronecan;
using windhover::hal::CanFrame;

TEST(DroneCanId, MessageIdLayout) {
  EXPECT_EQ(dc::message_id(8, dc::kRawCommandTypeId, 10), 0x0804060Au);
  EXPECT_EQ(dc::message_id(31, 0xFFFF, 127), 0x1FFFFF7Fu);
  EXPECT_EQ(dc::message_id(0, dc::kNodeStatusTypeId, 1), 0x00015501u);
}

TEST(DroneCanRawCommand, PacksCanFactsVector) {
  const std::array<std::int16_t, 4> cmd{0, 4096, 8191, -8192};
  std::array<std::uint8_t, 7> out{};
  const auto r = dc::pack_raw_command_payload(cmd, out);
  ASSERT_EQ(r.status, dc::Status::kOk);
  ASSERT_EQ(r.bytes, 7u);
  const std::array<std::uint8_t, 7> expected{0x00, 0x00, 0x01, 0x0F, 0xF7, 0xC0, 0x20};
  EXPECT_EQ(out, expected);
}

TEST(DroneCanRawCommand, EncodesCanFactsFrame) {
  const std::array<std::int16_t, 4> cmd{1000, 2000, 3000, 4000};
  CanFrame f;
  ASSERT_EQ(dc::encode_raw_command(cmd, 8, 10, 0, f), dc::Status::kOk);
  EXPECT_TRUE(f.extended);
  EXPECT_FALSE(f.remote);
  EXPECT_EQ(f.id, 0x0804060Au);
  ASSERT_EQ(f.len, 8);
  const std::array<std::uint8_t, 8> expected{0xE8, 0x0F, 0x40, 0x7B, 0x82, 0xE8, 0x0F, 0xC0};
  EXPECT_EQ(f.data, expected);

  dc::RawCommand rc;
  dc::TransferInfo info;
  ASSERT_EQ(dc::decode_raw_command(f, rc, info), dc::Status::kOk);
  ASSERT_EQ(rc.count, 4);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(rc.cmd[i], cmd[i]);
  EXPECT_EQ(info.priority, 8);
  EXPECT_EQ(info.source_node, 10);
  EXPECT_EQ(info.transfer_id, 0);
  EXPECT_EQ(info.type_id, dc::kRawCommandTypeId);
}

TEST(DroneCanRawCommand, Int14RoundTripEveryValueInEverySlot) {
  for (std::int32_t v = dc::kRawCommandMin; v <= dc::kRawCommandMax; ++v) {
    for (std::size_t slot = 0; slot < 4; ++slot) {
      // The neighbours carry the bitwise complement pattern to catch bleeding across fields.
      std::array<std::int16_t, 4> cmd{-1, 0, -8192, 8191};
      cmd[slot] = static_cast<std::int16_t>(v);
      CanFrame f;
      ASSERT_EQ(dc::encode_raw_command(cmd, 16, 42, static_cast<std::uint8_t>(v & 31), f),
                dc::Status::kOk);
      dc::RawCommand rc;
      dc::TransferInfo info;
      ASSERT_EQ(dc::decode_raw_command(f, rc, info), dc::Status::kOk);
      ASSERT_EQ(rc.count, 4);
      for (std::size_t i = 0; i < 4; ++i) ASSERT_EQ(rc.cmd[i], cmd[i]) << "v=" << v << " slot=" << slot;
      ASSERT_EQ(info.transfer_id, static_cast<std::uint8_t>(v & 31));
    }
  }
}

TEST(DroneCanRawCommand, FewerCommandsGiveShorterFrames) {
  // count = floor(8 * payload / 14): 1 -> 2 bytes, 2 -> 4, 3 -> 6, 0 -> tail only.
  const std::array<std::int16_t, 3> cmd{-1, 1234, -4321};
  for (std::size_t n = 0; n <= 3; ++n) {
    CanFrame f;
    ASSERT_EQ(dc::encode_raw_command(std::span(cmd.data(), n), 0, 1, 5, f), dc::Status::kOk);
    EXPECT_EQ(f.len, (14 * n + 7) / 8 + 1);
    EXPECT_EQ(f.data[f.len - 1], 0xC5);
    dc::RawCommand rc;
    dc::TransferInfo info;
    ASSERT_EQ(dc::decode_raw_command(f, rc, info), dc::Status::kOk);
    ASSERT_EQ(rc.count, n);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(rc.cmd[i], cmd[i]);
  }
}

TEST(DroneCanRawCommand, EncodeRejectsBadArguments) {
  const std::array<std::int16_t, 4> ok{0, 0, 0, 0};
  const std::array<std::int16_t, 5> five{0, 0, 0, 0, 0};
  const std::array<std::int16_t, 1> too_big{8192};
  const std::array<std::int16_t, 1> too_small{-8193};
  CanFrame f;
  EXPECT_EQ(dc::encode_raw_command(ok, 32, 10, 0, f), dc::Status::kBadArgument);
  EXPECT_EQ(dc::encode_raw_command(ok, 8, 0, 0, f), dc::Status::kBadArgument);
  EXPECT_EQ(dc::encode_raw_command(ok, 8, 128, 0, f), dc::Status::kBadArgument);
  EXPECT_EQ(dc::encode_raw_command(five, 8, 10, 0, f), dc::Status::kBadArgument);
  EXPECT_EQ(dc::encode_raw_command(too_big, 8, 10, 0, f), dc::Status::kBadArgument);
  EXPECT_EQ(dc::encode_raw_command(too_small, 8, 10, 0, f), dc::Status::kBadArgument);
}

TEST(DroneCanRawCommand, DecodeRejectsWrongFrames) {
  const std::array<std::int16_t, 4> cmd{1, 2, 3, 4};
  CanFrame good;
  ASSERT_EQ(dc::encode_raw_command(cmd, 8, 10, 3, good), dc::Status::kOk);
  dc::RawCommand rc;
  rc.count = 99;
  dc::TransferInfo info;
  info.source_node = 99;

  CanFrame f = good;
  f.extended = false;
  EXPECT_EQ(dc::decode_raw_command(f, rc, info), dc::Status::kNotExtended);
  f = good;
  f.remote = true;
  EXPECT_EQ(dc::decode_raw_command(f, rc, info), dc::Status::kNotExtended);
  f = good;
  f.id = dc::message_id(8, dc::kNodeStatusTypeId, 10);
  EXPECT_EQ(dc::decode_raw_command(f, rc, info), dc::Status::kWrongType);
  f = good;
  f.id |= 0x80u;
  EXPECT_EQ(dc::decode_raw_command(f, rc, info), dc::Status::kServiceFrame);
  f = good;
  f.id &= ~0x7Fu;
  EXPECT_EQ(dc::decode_raw_command(f, rc, info), dc::Status::kAnonymous);
  f = good;
  f.len = 0;
  EXPECT_EQ(dc::decode_raw_command(f, rc, info), dc::Status::kBadTail);
  // no end, no start, toggle set, neither start nor end
  for (const std::uint8_t tail : std::array<std::uint8_t, 4>{0x83, 0x43, 0xE3, 0x03}) {
    f = good;
    f.data[7] = tail;
    EXPECT_EQ(dc::decode_raw_command(f, rc, info), dc::Status::kBadTail) << int{tail};
  }
  EXPECT_EQ(rc.count, 99) << "out must stay untouched on failure";
  EXPECT_EQ(info.source_node, 99);
}

TEST(DroneCanTransferId, IncrementsAndWraps31To0) {
  dc::TransferId tid;
  for (int i = 0; i < 31; ++i) EXPECT_EQ(tid.take(), i);
  EXPECT_EQ(tid.take(), 31);
  EXPECT_EQ(tid.take(), 0);
  EXPECT_EQ(tid.value(), 1);
  EXPECT_EQ(dc::TransferId(33).value(), 1);
}

TEST(DroneCanNodeStatus, RoundTrip) {
  dc::NodeStatus ns;
  ns.uptime_sec = 0xDEADBEEF;
  ns.health = static_cast<std::uint8_t>(dc::Health::kCritical);
  ns.mode = static_cast<std::uint8_t>(dc::Mode::kMaintenance);
  ns.sub_mode = 5;
  ns.vendor_specific_status_code = 0xA55A;
  CanFrame f;
  ASSERT_EQ(dc::encode_node_status(ns, 16, 125, 31, f), dc::Status::kOk);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, dc::message_id(16, 341, 125));
  ASSERT_EQ(f.len, 8);
  // uint32 little-endian, then health|mode|sub_mode MSB first, uint16 little-endian, tail.
  const std::array<std::uint8_t, 8> expected{0xEF, 0xBE, 0xAD, 0xDE,
                                             0b11'010'101, 0x5A, 0xA5, 0xDF};
  EXPECT_EQ(f.data, expected);
  dc::NodeStatus back;
  dc::TransferInfo info;
  ASSERT_EQ(dc::decode_node_status(f, back, info), dc::Status::kOk);
  EXPECT_EQ(back.uptime_sec, ns.uptime_sec);
  EXPECT_EQ(back.health, ns.health);
  EXPECT_EQ(back.mode, ns.mode);
  EXPECT_EQ(back.sub_mode, ns.sub_mode);
  EXPECT_EQ(back.vendor_specific_status_code, ns.vendor_specific_status_code);
  EXPECT_EQ(info.source_node, 125);
  EXPECT_EQ(info.priority, 16);
  EXPECT_EQ(info.transfer_id, 31);
}

TEST(DroneCanNodeStatus, RoundTripAllHealthModeSubMode) {
  for (std::uint8_t h = 0; h < 4; ++h) {
    for (std::uint8_t m = 0; m < 8; ++m) {
      for (std::uint8_t s = 0; s < 8; ++s) {
        dc::NodeStatus ns{static_cast<std::uint32_t>(h * 1000 + m * 10 + s), h, m, s,
                          static_cast<std::uint16_t>(h ^ m ^ s)};
        CanFrame f;
        ASSERT_EQ(dc::encode_node_status(ns, 24, 1, 0, f), dc::Status::kOk);
        dc::NodeStatus back;
        dc::TransferInfo info;
        ASSERT_EQ(dc::decode_node_status(f, back, info), dc::Status::kOk);
        EXPECT_EQ(back.uptime_sec, ns.uptime_sec);
        EXPECT_EQ(back.health, h);
        EXPECT_EQ(back.mode, m);
        EXPECT_EQ(back.sub_mode, s);
        EXPECT_EQ(back.vendor_specific_status_code, ns.vendor_specific_status_code);
      }
    }
  }
}

TEST(DroneCanNodeStatus, RejectsOutOfRangeFieldsAndWrongLength) {
  CanFrame f;
  EXPECT_EQ(dc::encode_node_status({0, 4, 0, 0, 0}, 16, 1, 0, f), dc::Status::kBadArgument);
  EXPECT_EQ(dc::encode_node_status({0, 0, 8, 0, 0}, 16, 1, 0, f), dc::Status::kBadArgument);
  EXPECT_EQ(dc::encode_node_status({0, 0, 0, 8, 0}, 16, 1, 0, f), dc::Status::kBadArgument);
  ASSERT_EQ(dc::encode_node_status({1, 0, 0, 0, 0}, 16, 1, 0, f), dc::Status::kOk);
  f.data[6] = f.data[7];  // drop one payload byte: tail moves to index 6
  f.len = 7;
  dc::NodeStatus back;
  dc::TransferInfo info;
  EXPECT_EQ(dc::decode_node_status(f, back, info), dc::Status::kBadLength);
}
