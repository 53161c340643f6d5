#include <gtest/gtest.h>

#include "drivers/crc16.hpp"

using htetro::fw::crc16_update;
using htetro::fw::crc16_xmodem;

namespace {
const uint8_t kCheck[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
}

TEST(FwCrc16, XmodemCheckValue) {
  EXPECT_EQ(crc16_xmodem(kCheck, 9), 0x31C3);
}

TEST(FwCrc16, CcittFalseCheckValue) {
  EXPECT_EQ(crc16_update(0xFFFF, kCheck, 9), 0x29B1);
}

TEST(FwCrc16, IncrementalEqualsOneShot) {
  const uint16_t part = crc16_xmodem(kCheck, 4);
  EXPECT_EQ(crc16_update(part, kCheck + 4, 5), 0x31C3);
}
