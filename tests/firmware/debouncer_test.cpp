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

TEST(Debouncer, ShortOpeningIsRememberedUntilTaken) {
  Debouncer d;
  d.reset(5, 0x7F);
  for (int i = 0; i < 8; ++i) d.update(0x7E);  // bit 0 open for 8 samples
  EXPECT_EQ(d.stable(), 0x7E);
  for (int i = 0; i < 10; ++i) d.update(0x7F);  // closed again
  EXPECT_EQ(d.stable(), 0x7F);
  EXPECT_EQ(d.take_opened(), 0x01);
  EXPECT_EQ(d.take_opened(), 0x00);  // read-and-clear
}

TEST(Debouncer, ClosingAndBouncesAreNotOpenings) {
  Debouncer d;
  d.reset(5, 0x00);
  for (int i = 0; i < 6; ++i) d.update(0x03);  // closes
  const uint8_t bounce[] = {0x02, 0x03, 0x02, 0x02, 0x03};  // bit 0 bounces < 5 samples
  for (uint8_t s : bounce) d.update(s);
  EXPECT_EQ(d.stable(), 0x03);
  EXPECT_EQ(d.take_opened(), 0x00);
}
