// The failsafe status frame 0x120: layout, round trip, and rejection of damaged frames.
#include "firmware/can/status_frame.hpp"

#include <gtest/gtest.h>

using namespace windhover::can;

TEST(FcStatusFrameTest, RoundTripAndLayout) {
  FcStatus s;
  s.level = 2;
  s.reason = 5;
  s.transitions = 0x1234;
  s.at_tick = 0xBEEF;
  const auto f = encode_fc_status(s, AliveCounter(7));
  EXPECT_EQ(f.id, kIdFcStatus);
  EXPECT_FALSE(f.extended);
  EXPECT_EQ(f.len, 8u);
  EXPECT_EQ(f.data[1], 7u);
  EXPECT_EQ(f.data[2], 2u);
  EXPECT_EQ(f.data[3], 5u);
  EXPECT_EQ(f.data[4], 0x34u);  // little-endian, byte aligned (as the DBC says)
  EXPECT_EQ(f.data[5], 0x12u);
  EXPECT_EQ(f.data[6], 0xEFu);
  EXPECT_EQ(f.data[7], 0xBEu);
  EXPECT_EQ(f.data[0], e2e_crc(kIdFcStatus, f.data));
  FcStatus back;
  std::uint8_t counter = 0;
  ASSERT_EQ(decode_fc_status(f, back, counter), RxStatus::kOkFirst);
  EXPECT_EQ(counter, 7u);
  EXPECT_EQ(back.level, 2u);
  EXPECT_EQ(back.reason, 5u);
  EXPECT_EQ(back.transitions, 0x1234u);
  EXPECT_EQ(back.at_tick, 0xBEEFu);
}

TEST(FcStatusFrameTest, RejectsDamagedFrames) {
  const auto good = encode_fc_status({3, 1, 2, 100}, AliveCounter(14));
  FcStatus out;
  std::uint8_t counter = 0;
  for (std::size_t byte = 0; byte < 8; ++byte) {
    for (unsigned bit = 0; bit < 8; ++bit) {
      auto f = good;
      f.data[byte] = static_cast<std::uint8_t>(f.data[byte] ^ (1u << bit));
      EXPECT_EQ(decode_fc_status(f, out, counter), RxStatus::kBadCrc) << byte << " " << bit;
    }
  }
  auto short_frame = good;
  short_frame.len = 7;
  EXPECT_EQ(decode_fc_status(short_frame, out, counter), RxStatus::kBadDlc);
  auto other = good;
  other.id = 0x121;
  EXPECT_EQ(decode_fc_status(other, out, counter), RxStatus::kUnknownId);
  auto ext = good;
  ext.extended = true;
  EXPECT_EQ(decode_fc_status(ext, out, counter), RxStatus::kUnknownId);
  auto c15 = good;
  c15.data[1] = 15;
  c15.data[0] = e2e_crc(kIdFcStatus, c15.data);
  EXPECT_EQ(decode_fc_status(c15, out, counter), RxStatus::kMalformed);
}
