#include <gtest/gtest.h>

#include <cmath>

#include "drivers/units.hpp"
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
  EXPECT_EQ(rad_s_to_qpps(1.0f, kCpr), 9778);  // 9778.49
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

// The tick's integer conversion: within one count of the exact product
// (double) for every mrad/s value, at the default and at extreme gearings.
TEST(Units, IntegerQppsMatchesTheExactProductWithinOneCount) {
  for (const double cpr : {4096.0, 61440.0, 2048.0 * 3.7, 1e6 * 1e4}) {
    const QppsScale s = qpps_scale(static_cast<float>(cpr));
    const double per_mrad = static_cast<double>(static_cast<float>(cpr)) / (2.0 * M_PI) * 1e-3;
    for (int32_t m = -32767; m <= 32767; m += 7) {
      const double exact = m * per_mrad;
      const int32_t q = mrad_s_to_qpps(static_cast<int16_t>(m), s);
      const uint64_t a = static_cast<uint64_t>(std::abs(m));
      if (a < s.sat_mrad) {  // the integer formula itself (64-bit), bit for bit
        const uint64_t r = a * s.whole + ((a * s.frac + 0x8000u) >> 16);
        ASSERT_EQ(q, m < 0 ? -static_cast<int64_t>(r) : static_cast<int64_t>(r)) << cpr << " " << m;
      }
      if (exact >= kQppsLimit || exact <= -kQppsLimit) {
        EXPECT_EQ(q, exact > 0 ? kQppsLimit : -kQppsLimit) << cpr << " " << m;
      } else if (std::abs(exact) < kQppsLimit * 0.999) {
        // float has 24 bits: the scale itself is good to ~1e-7 relative
        EXPECT_NEAR(q, exact, 1.0 + std::abs(exact) * 2e-7) << cpr << " " << m;
      }
    }
  }
  const QppsScale d = qpps_scale(kCpr);
  EXPECT_EQ(mrad_s_to_qpps(1000, d), 9778);  // 9778.49, as the float path
  EXPECT_EQ(mrad_s_to_qpps(-1000, d), -9778);
  EXPECT_EQ(mrad_s_to_qpps(0, d), 0);
  EXPECT_EQ(mrad_s_to_qpps(1, d), 10);  // 9.78
}
