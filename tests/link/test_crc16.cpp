#include "htetro/link/crc16.hpp"

#include <gtest/gtest.h>

#include <cstring>

using htetro::link::crc16;
using htetro::link::crc16_update;

TEST(Crc16, CcittFalseCheckValueOf123456789) {
  const char* s = "123456789";
  EXPECT_EQ(crc16(reinterpret_cast<const uint8_t*>(s), std::strlen(s)), 0x29B1);
}

TEST(Crc16, EmptyInputIsTheInitialValue) { EXPECT_EQ(crc16(nullptr, 0), 0xFFFF); }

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
