#include <gtest/gtest.h>

#include <cstring>

#include "htetro/link/crc16.hpp"

using htetro::link::crc16;
using htetro::link::crc16_update;

TEST(Crc16, CcittFalseCheckValueOf123456789) {
  const char* s = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const uint8_t*>(s), std::strlen(s)), 0x29B1);
}

TEST(Crc16, EmptyInputIsTheInitialValue) {
  EXPECT_EQ(crc16(nullptr, 0), 0xFFFF);
}

TEST(Crc16, SingleByteMatchesReference) {
  const uint8_t a = 'A';
  EXPECT_EQ(crc16(&a, 1), 0xB915);  // reference: bitwise CCITT-FALSE in Python
}

TEST(Crc16, IncrementalEqualsWhole) {
  uint8_t data[64];
  for (int i = 0; i < 64; ++i) data[i] = static_cast<uint8_t>(i * 37 + 5);
  uint16_t c = htetro::link::kCrcInit;
  for (int i = 0; i < 64; ++i) c = crc16_update(c, data[i]);
  EXPECT_EQ(c, crc16(data, 64));
}

TEST(Crc16, DetectsEverySingleBitFlip) {
  uint8_t data[20];
  for (int i = 0; i < 20; ++i) data[i] = static_cast<uint8_t>(i * 11);
  const uint16_t good = crc16(data, 20);
  for (int bit = 0; bit < 160; ++bit) {
    data[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    EXPECT_NE(crc16(data, 20), good) << "bit " << bit;
    data[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
  }
}

// The table is the bit loop precomputed: every (crc, byte) pair folds alike.
TEST(Crc16, TableEqualsTheBitLoopForEveryByteAndManyStates) {
  uint32_t x = 12345u;
  for (int k = 0; k < 4096; ++k) {
    x = x * 1664525u + 1013904223u;
    const uint16_t crc = static_cast<uint16_t>(x >> 8);
    for (int b = 0; b < 256; ++b) {
      ASSERT_EQ(crc16_update(crc, static_cast<uint8_t>(b)),
                htetro::link::crc16_update_bitwise(crc, static_cast<uint8_t>(b)))
          << "crc " << crc << " byte " << b;
    }
  }
}

TEST(Crc16, XmodemCheckValueFromInitZero) {
  const char* s = "123456789";
  EXPECT_EQ(crc16_update(0x0000, reinterpret_cast<const uint8_t*>(s), std::strlen(s)), 0x31C3);
}
