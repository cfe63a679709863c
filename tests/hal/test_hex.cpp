// hal/hex.hpp: the one hex-digit parser of SLCAN, the image's command line and candump logs.
#include "hal/hex.hpp"

#include <gtest/gtest.h>

#include <cstdint>

using windhover::hal::hex_value;
using windhover::hal::parse_hex;

TEST(Hex, DigitsOfBothCasesAndNothingElse) {
  EXPECT_EQ(hex_value('0'), 0);
  EXPECT_EQ(hex_value('9'), 9);
  EXPECT_EQ(hex_value('a'), 10);
  EXPECT_EQ(hex_value('F'), 15);
  for (char c : {'g', 'G', '/', ':', '@', '`', ' ', '\0', 'x'}) EXPECT_EQ(hex_value(c), -1) << int(c);
}

TEST(Hex, ParsesUpToTheTypesWidthAndRefusesTheRest) {
  std::uint32_t v = 7;
  EXPECT_TRUE(parse_hex("1fFfFfFf", v));
  EXPECT_EQ(v, 0x1FFFFFFFu);
  EXPECT_TRUE(parse_hex("0", v));
  EXPECT_EQ(v, 0u);
  v = 7;
  EXPECT_FALSE(parse_hex("", v));           // no digit is no number
  EXPECT_FALSE(parse_hex("123456789", v));  // 9 digits do not fit 32 bits
  EXPECT_FALSE(parse_hex("12g4", v));
  EXPECT_EQ(v, 7u);  // unchanged on refusal
  std::uint8_t b = 0;
  EXPECT_TRUE(parse_hex("A5", b));
  EXPECT_EQ(b, 0xA5);
  EXPECT_FALSE(parse_hex("100", b));
  std::uint64_t w = 0;
  EXPECT_TRUE(parse_hex("3ff0000000000000", w));  // 1.0's bits, as the image's command line has them
  EXPECT_EQ(w, 0x3FF0000000000000ull);
}

static_assert(windhover::hal::hex_value('c') == 12, "usable in constant expressions");
