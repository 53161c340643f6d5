#include <gtest/gtest.h>

#include "drivers/debouncer.hpp"

using htetro::fw::Debouncer;

// Samples every 1 ms: a change is accepted at the first sample 5 ms after
// the first sample that saw it.
TEST(Debouncer, ChangeAcceptedAfterTheWindowOfTime) {
  Debouncer d;
  d.reset(5, 0x00);
  uint32_t t = 1000;
  for (int i = 0; i < 5; ++i, t += 1000) EXPECT_EQ(d.update(0x01, t), 0x00) << i;
  EXPECT_EQ(d.update(0x01, t), 0x01);  // 5 ms after the first
}

// The AVR main loop takes one pass per ~20 ms while the control tick runs:
// the count of samples must not matter, only their time (issue 11 item 11;
// the pass-counting debouncer needed 5 passes = ~100 ms).
TEST(Debouncer, SparseSamplesAcceptAtTheSecondSample) {
  Debouncer d;
  d.reset(5, 0x7F);
  EXPECT_EQ(d.update(0x7E, 20000), 0x7F);
  EXPECT_EQ(d.update(0x7E, 40000), 0x7E);
  EXPECT_EQ(d.take_opened(), 0x01);
}

TEST(Debouncer, BounceShorterThanTheWindowIsIgnored) {
  Debouncer d;
  d.reset(5, 0x7F);
  const uint8_t bounce[] = {0x7E, 0x7F, 0x7E, 0x7E, 0x7F, 0x7E, 0x7E, 0x7E,
                            0x7E, 0x7F, 0x7E, 0x7E, 0x7E, 0x7E, 0x7E};
  uint32_t t = 0;
  for (uint8_t s : bounce) EXPECT_EQ(d.update(s, t += 1000), 0x7F) << t;
  EXPECT_EQ(d.take_opened(), 0x00);
}

TEST(Debouncer, BitsAreIndependent) {
  Debouncer d;
  d.reset(3, 0x00);
  d.update(0x03, 0);
  d.update(0x01, 1000);  // bit 1 bounces back, bit 0 keeps waiting
  EXPECT_EQ(d.update(0x03, 3000), 0x01);
  d.update(0x03, 5000);
  EXPECT_EQ(d.update(0x03, 6000), 0x03);  // bit 1: 3 ms since its sample at 3 ms
}

TEST(Debouncer, ZeroWindowMeansNoFiltering) {
  Debouncer d;
  d.reset(0, 0x00);
  EXPECT_EQ(d.update(0x40, 10), 0x40);
  EXPECT_EQ(d.update(0x00, 10), 0x00);
}

TEST(Debouncer, TimestampsMayWrap) {
  Debouncer d;
  d.reset(5, 0x01);
  EXPECT_EQ(d.update(0x00, 0xFFFFF000u), 0x01);
  EXPECT_EQ(d.update(0x00, 0x00000100u), 0x01);  // 4.35 ms later
  EXPECT_EQ(d.update(0x00, 0x00000400u), 0x00);  // 5.12 ms later
}

TEST(Debouncer, ShortOpeningIsRememberedUntilTaken) {
  Debouncer d;
  d.reset(5, 0x7F);
  uint32_t t = 0;
  for (int i = 0; i < 8; ++i) d.update(0x7E, t += 1000);  // bit 0 open for 8 ms
  EXPECT_EQ(d.stable(), 0x7E);
  for (int i = 0; i < 10; ++i) d.update(0x7F, t += 1000);  // closed again
  EXPECT_EQ(d.stable(), 0x7F);
  EXPECT_EQ(d.take_opened(), 0x01);
  EXPECT_EQ(d.take_opened(), 0x00);  // read-and-clear
}

TEST(Debouncer, ClosingAndBouncesAreNotOpenings) {
  Debouncer d;
  d.reset(5, 0x00);
  uint32_t t = 0;
  for (int i = 0; i < 7; ++i) d.update(0x03, t += 1000);  // closes
  EXPECT_EQ(d.stable(), 0x03);
  const uint8_t bounce[] = {0x02, 0x03, 0x02, 0x02, 0x03};  // bit 0 bounces < 5 ms
  for (uint8_t s : bounce) d.update(s, t += 1000);
  EXPECT_EQ(d.stable(), 0x03);
  EXPECT_EQ(d.take_opened(), 0x00);
}
