#include "drivers/debouncer.hpp"

#include <gtest/gtest.h>

using htetro::fw::Debouncer;

TEST(Debouncer, ChangeAcceptedAfterNConsecutiveSamples) {
  Debouncer d;
  d.reset(5, 0x00);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(d.update(0x01), 0x00) << i;
  EXPECT_EQ(d.update(0x01), 0x01);
}

TEST(Debouncer, BounceShorterThanNIsIgnored) {
  Debouncer d;
  d.reset(5, 0x7F);
  const uint8_t bounce[] = {0x7E, 0x7F, 0x7E, 0x7E, 0x7F, 0x7E, 0x7E, 0x7E, 0x7E, 0x7F};
  for (uint8_t s : bounce) EXPECT_EQ(d.update(s), 0x7F);
}

TEST(Debouncer, BitsAreIndependent) {
  Debouncer d;
  d.reset(3, 0x00);
  d.update(0x03);
  d.update(0x01);  // bit 1 bounces back, bit 0 keeps counting
  EXPECT_EQ(d.update(0x03), 0x01);
  d.update(0x03);
  EXPECT_EQ(d.update(0x03), 0x03);
}

TEST(Debouncer, OneSampleMeansNoFiltering) {
  Debouncer d;
  d.reset(0, 0x00);  // clamped to 1
  EXPECT_EQ(d.update(0x40), 0x40);
  EXPECT_EQ(d.update(0x00), 0x00);
}
