#include "drivers/units.hpp"

#include <gtest/gtest.h>

#include "htetro/scalar_math.hpp"

using namespace htetro::fw;

namespace {
constexpr float kTwoPi = 2.0f * htetro::sm::pi<float>();
constexpr float kCpr = 2048.0f * 30.0f;  // default: 512-line encoder x4, 30:1 gear
}  // namespace

TEST(Units, OneTurnPerSecondIsCountsPerRev) {
  EXPECT_EQ(rad_s_to_qpps(kTwoPi, 4096.0f), 4096);
  EXPECT_EQ(rad_s_to_qpps(-kTwoPi, 4096.0f), -4096);
  EXPECT_EQ(rad_s_to_qpps(kTwoPi, kCpr), 61440);
}

TEST(Units, RoundsToNearest) {
  EXPECT_EQ(rad_s_to_qpps(1.0f, kCpr), 9778);    // 9778.49
  EXPECT_EQ(rad_s_to_qpps(-1.0f, kCpr), -9778);
  EXPECT_EQ(rad_s_to_qpps(1.0001f, kCpr), 9779);  // 9779.46
  EXPECT_EQ(rad_s_to_qpps(0.0f, kCpr), 0);
}

TEST(Units, InverseRoundTripsWithinOneCount) {
  for (float w = -15.0f; w <= 15.0f; w += 0.37f) {
    const int32_t q = rad_s_to_qpps(w, kCpr);
    EXPECT_NEAR(qpps_to_rad_s(q, kCpr), w, kTwoPi / kCpr) << w;
  }
}

TEST(Units, SaturatesAndRejectsNan) {
  EXPECT_EQ(rad_s_to_qpps(1e12f, kCpr), kQppsLimit);
  EXPECT_EQ(rad_s_to_qpps(-1e12f, kCpr), -kQppsLimit);
  EXPECT_EQ(rad_s_to_qpps(0.0f / 0.0f, kCpr), 0);
}
