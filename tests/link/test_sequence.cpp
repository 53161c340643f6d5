#include <gtest/gtest.h>

#include "htetro/link/sequence.hpp"

namespace hl = htetro::link;
using hl::Error;

TEST(SeqTracker, RefusesEverythingBeforeAHello) {
  hl::SeqTracker s;
  EXPECT_EQ(s.check(1), Error::NoHandshake);
  s.reset(100);
  EXPECT_EQ(s.check(101), Error::Ok);
  s.invalidate();
  EXPECT_EQ(s.check(101), Error::NoHandshake);
}

TEST(SeqTracker, NewDuplicateAndStale) {
  hl::SeqTracker s;
  s.reset(10);
  EXPECT_EQ(s.check(10), Error::Duplicate);
  EXPECT_EQ(s.check(9), Error::Stale);
  EXPECT_EQ(s.check(11), Error::Ok);
  EXPECT_EQ(s.check(20), Error::Ok);  // gaps are fine: lost frames
  s.consume(20);
  EXPECT_EQ(s.check(11), Error::Stale);  // a replay of an older frame
  EXPECT_EQ(s.check(20), Error::Duplicate);
  EXPECT_EQ(s.last(), 20);
}

TEST(SeqTracker, WrapsAround) {
  hl::SeqTracker s;
  s.reset(65534);
  EXPECT_EQ(s.check(65535), Error::Ok);
  EXPECT_EQ(s.check(0), Error::Ok);
  EXPECT_EQ(s.check(5), Error::Ok);
  s.consume(3);
  EXPECT_EQ(s.check(65535), Error::Stale);
  EXPECT_EQ(s.check(4), Error::Ok);
}

TEST(SeqTracker, HalfWindowBoundary) {
  EXPECT_EQ(hl::seq_distance(32767, 0), 32767);
  EXPECT_EQ(hl::seq_distance(32768, 0), -32768);
  EXPECT_EQ(hl::seq_distance(0, 1), -1);
  hl::SeqTracker s;
  s.reset(0);
  EXPECT_EQ(s.check(32767), Error::Ok);
  EXPECT_EQ(s.check(32768), Error::Stale);
}
