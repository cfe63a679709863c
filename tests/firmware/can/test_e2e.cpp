// CRC-8 SAE J1850 core, the profile-1 frame CRC, the alive counter and the counter state machine.
#include "firmware/can/e2e.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string_view>

using namespace windhover::can;

namespace {
std::span<const std::uint8_t> bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}
}  // namespace

TEST(Crc8J1850, PublishedCheckValue) {
  // CRC-8/SAE-J1850: poly 0x1D, init 0xFF, xorout 0xFF, check("123456789") = 0x4B.
  EXPECT_EQ(crc8_j1850(bytes("123456789"), 0xFF, 0xFF), 0x4B);
}

TEST(Crc8J1850, ProfileOneParameters) {
  // init 0x00, xorout 0x00, as E2E profile 1 uses here; value from an independent
  // bitwise implementation (Python, see docs/can-protocol.md).
  EXPECT_EQ(crc8_j1850(bytes("123456789"), 0x00, 0x00), 0x37);
  EXPECT_EQ(crc8_j1850({}, 0x00, 0x00), 0x00);
  EXPECT_EQ(crc8_j1850({}, 0xFF, 0xFF), 0x00);
}

TEST(E2eCrc, CoversDataIdLowByteFirstThenBytes1To7) {
  // 0x100, counter 3, A raw 1, B raw -1: CRC over 00 01 | 03 01 00 00 FF FF FF = 0x75.
  std::array<std::uint8_t, 8> d{0x00, 0x03, 0x01, 0x00, 0x00, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(e2e_crc(0x100, d), 0x75);
  const std::array<std::uint8_t, 9> manual{0x00, 0x01, 0x03, 0x01, 0x00, 0x00, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(e2e_crc(0x100, d), crc8_j1850(manual, 0, 0));
  d[0] = 0xAA;  // byte 0 is not covered
  EXPECT_EQ(e2e_crc(0x100, d), 0x75);
  EXPECT_NE(e2e_crc(0x101, d), 0x75) << "the data ID must be covered";
}

TEST(AliveCounter, WrapsFourteenToZeroAndNeverHoldsFifteen) {
  AliveCounter c;
  for (int i = 0; i < 14; ++i) {
    EXPECT_EQ(c.value(), i);
    c.advance();
  }
  EXPECT_EQ(c.value(), 14);
  c.advance();
  EXPECT_EQ(c.value(), 0);
  EXPECT_EQ(AliveCounter(15).value(), 0);
  EXPECT_EQ(AliveCounter(14).next().value(), 0);
}

TEST(AliveDelta, Modulo15) {
  EXPECT_EQ(alive_delta(0, 14), 1);
  EXPECT_EQ(alive_delta(5, 5), 0);
  EXPECT_EQ(alive_delta(1, 14), 2);
  EXPECT_EQ(alive_delta(14, 0), 14);
}

TEST(E2eCounterCheck, ProfileOneStates) {
  E2eCounterCheck c(2);
  EXPECT_EQ(c.check(7).status, RxStatus::kOkFirst);
  EXPECT_EQ(c.check(7).status, RxStatus::kRepeated);
  EXPECT_EQ(c.check(8).status, RxStatus::kOk);
  const auto lost = c.check(10);
  EXPECT_EQ(lost.status, RxStatus::kOkSomeLost);
  EXPECT_EQ(lost.lost, 1);
  EXPECT_EQ(c.check(13).status, RxStatus::kWrongSequence);
  // Resynchronised on the wrong-sequence frame: the next one is judged against 13.
  EXPECT_EQ(c.check(14).status, RxStatus::kOk);
  EXPECT_EQ(c.check(0).status, RxStatus::kOk) << "wrap 14 -> 0";
  EXPECT_EQ(c.check(0).status, RxStatus::kRepeated);
}

TEST(E2eCounterCheck, MaxDeltaOneIsLockstep) {
  E2eCounterCheck c(1);
  EXPECT_EQ(c.check(0).status, RxStatus::kOkFirst);
  EXPECT_EQ(c.check(2).status, RxStatus::kWrongSequence);
  EXPECT_EQ(c.check(3).status, RxStatus::kOk);
  EXPECT_EQ(E2eCounterCheck(0).max_delta(), 1);
  EXPECT_EQ(E2eCounterCheck(200).max_delta(), 14);
}

TEST(E2eCounterCheck, RepeatedDoesNotMoveTheReference) {
  E2eCounterCheck c(2);
  c.check(3);
  EXPECT_EQ(c.check(3).status, RxStatus::kRepeated);
  EXPECT_EQ(c.last(), 3);
  EXPECT_EQ(c.check(4).status, RxStatus::kOk);
}

static_assert(crc8_j1850_update(0x00, 0x01) == kCrc8J1850Poly, "table entry 1 is the poly");
