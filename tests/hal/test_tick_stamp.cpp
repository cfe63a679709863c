// hal/slcan/tick_stamp.hpp: the timer mode's stamp line, written by the image and read by
// windhover-pil --realtime.
#include "hal/slcan/tick_stamp.hpp"

#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "hal/slcan/slcan_codec.hpp"

namespace sl = windhover::hal::slcan;

TEST(TickStamp, RoundTripsEveryFieldToItsFullWidth) {
  for (const sl::TickStamp s : {sl::TickStamp{1, 0, 0}, sl::TickStamp{1500, 312'345, 40},
                                sl::TickStamp{0xFFFFFFFFu, 0xDEADBEEFu, 0x01234567u}}) {
    const sl::TickStampLine line = sl::encode_tick_stamp(s);
    ASSERT_EQ(line.back(), '\r');
    sl::TickStamp back;
    ASSERT_TRUE(sl::decode_tick_stamp(std::string_view(line.data(), line.size() - 1), back));
    EXPECT_EQ(back.tick, s.tick);
    EXPECT_EQ(back.command_counts, s.command_counts);
    EXPECT_EQ(back.dispatch_counts, s.dispatch_counts);
  }
  const sl::TickStampLine line = sl::encode_tick_stamp({0x5DC, 0x3D090, 0x28});
  EXPECT_EQ(std::string(line.data(), line.size()), "z000005DC0003D09000000028\r");
}

TEST(TickStamp, RefusesOtherLinesAndLeavesTheStampAlone) {
  sl::TickStamp s{7, 8, 9};
  for (std::string_view bad : {"", "z", "z000005DC0003D0900000002", "z000005DC0003D090000000288",
                               "Z000005DC0003D09000000028", "z000005DC0003D09g00000028",
                               "t1238112233445566778", "A"}) {
    EXPECT_FALSE(sl::decode_tick_stamp(bad, s)) << bad;
  }
  EXPECT_EQ(s.tick, 7u);
  EXPECT_EQ(s.command_counts, 8u);
  EXPECT_EQ(s.dispatch_counts, 9u);
}

TEST(TickStamp, IsNoFrameForTheSlcanDecoder) {
  // A host or slcand that does not know the stamp sees an unknown command, not a bad frame.
  const sl::TickStampLine line = sl::encode_tick_stamp({1, 2, 3});
  windhover::hal::CanFrame f;
  EXPECT_EQ(sl::decode(std::string_view(line.data(), line.size() - 1), f), sl::DecodeStatus::kNotAFrame);
}
