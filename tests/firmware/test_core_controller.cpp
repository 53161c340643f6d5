// The core's integer boundary (app/core_controller.hpp): Q16 wheel rates to
// mrad/s without float, exactly rounded, and the same as the float
// conversion the supervisor offers (mrad_from_rad) wherever float itself
// rounds exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "app/core_controller.hpp"
#include "app/supervisor.hpp"

namespace {

using namespace htetro::fw;

/// q16 x 1000 / 2^16 rounded half away from zero, saturated (64-bit reference).
int64_t exact_mrad(int32_t q16) {
  const int64_t m = std::llabs(static_cast<int64_t>(q16)) * 1000;
  int64_t r = (m + 32768) >> 16;
  if (r > 32767) r = 32767;
  return q16 < 0 ? -r : r;
}

TEST(CoreBoundary, MradFromQ16IsExactlyRoundedAndAgreesWithTheFloatConversion) {
  long checked = 0, float_differs = 0;
  for (int64_t q = -(1LL << 22); q <= (1LL << 22); q += 3) {
    const int32_t q16 = static_cast<int32_t>(q);
    ASSERT_EQ(mrad_from_q16(q16), exact_mrad(q16)) << "q16 " << q16;
    // Float: q16 / 2^16 is exact, x 1000 rounds to 24 bits: at most one
    // mrad/s apart, and only next to a tie.
    const int diff = mrad_from_q16(q16) - mrad_from_rad(static_cast<float>(q16) / 65536.0f);
    ASSERT_LE(std::abs(diff), 1) << "q16 " << q16;
    float_differs += diff != 0 ? 1 : 0;
    ++checked;
  }
  EXPECT_LE(float_differs * 1000, checked);
  // Ties round away from zero: 0.5 mrad/s is q16 = 32.768, so 4096 / 125.
  EXPECT_EQ(mrad_from_q16(0), 0);
  EXPECT_EQ(mrad_from_q16(65536), 1000);
  EXPECT_EQ(mrad_from_q16(-65536), -1000);
  EXPECT_EQ(mrad_from_q16(33), 1);    // 0.5035 mrad/s
  EXPECT_EQ(mrad_from_q16(32), 0);    // 0.4883 mrad/s
  EXPECT_EQ(mrad_from_q16(-33), -1);  // symmetric
  // Saturation: 40 rad/s is beyond the int16 mrad range.
  EXPECT_EQ(mrad_from_q16(40 * 65536), kMradMax);
  EXPECT_EQ(mrad_from_q16(-40 * 65536), -kMradMax);
}

// Binary angle -> 1e-4 rad in integers: the exact value rounded to nearest
// except within 1e-4 of a tie (the constant and the dropped low products,
// < 3e-5 units), on random angles of every sign and the extremes.
TEST(CoreBoundary, E4FromAngleIsRoundedToNearest) {
  const double per_unit = 2.0 * 3.14159265358979323846 * 1e4 / 4294967296.0;
  uint32_t x = 3;
  long near_tie = 0;
  for (int n = 0; n < 1000000; ++n) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    const int32_t a = static_cast<int32_t>(x) >> (n % 20);
    const double exact = static_cast<double>(a) * per_unit;
    const double rounded = std::floor(exact + 0.5);
    const int got = e4_from_angle(a);
    if (std::fabs(exact - std::floor(exact) - 0.5) < 1e-4) {
      ++near_tie;
      ASSERT_LE(std::fabs(got - exact), 0.5001) << a;
    } else {
      ASSERT_EQ(got, static_cast<int>(rounded)) << a;
    }
  }
  EXPECT_LT(near_tie, 1000);
  EXPECT_EQ(e4_from_angle(0), 0);
  EXPECT_EQ(e4_from_angle(1 << 30), 15708);  // pi / 2
  EXPECT_EQ(e4_from_angle(-(1 << 30)), -15708);
  EXPECT_EQ(e4_from_angle(htetro::fixed::kInt32Min), -31416);  // -pi
  EXPECT_EQ(e4_from_angle(htetro::fixed::kInt32Max), 31416);
}

// The propulsion scale [Q30, 0..1] -> 1e-4: rounded to nearest except
// within 1e-4 of a tie (the multiply's floor, < 6e-5 units), 0 and 1 exact.
TEST(CoreBoundary, E4FromScaleIsRoundedToNearest) {
  long near_tie = 0, checked = 0;
  for (int64_t s = 0; s <= (1LL << 30); s += 997) {
    const double exact = static_cast<double>(s) * 1e4 / 1073741824.0;
    const int got = e4_from_scale_q30(static_cast<int32_t>(s));
    if (std::fabs(exact - std::floor(exact) - 0.5) < 1e-4) {
      ++near_tie;
      ASSERT_LE(std::fabs(got - exact), 0.5001) << s;
    } else {
      ASSERT_EQ(got, static_cast<int>(std::floor(exact + 0.5))) << s;
    }
    ++checked;
  }
  EXPECT_LT(near_tie * 1000, checked);
  EXPECT_EQ(e4_from_scale_q30(0), 0);
  EXPECT_EQ(e4_from_scale_q30(1 << 30), 10000);
  EXPECT_EQ(e4_from_scale_q30(1 << 29), 5000);
}

// dt [us] -> Q16 s by its inline multiply: the rounded 4295 / 2^16 over
// every dt the firmware can pass (1 us .. 1 s).
TEST(CoreBoundary, DtQ16FromUsIsTheRoundedProduct) {
  for (uint32_t us = 0; us <= 1000000u; ++us) {
    ASSERT_EQ(dt_q16_from_us(us), static_cast<int32_t>((static_cast<uint64_t>(us) * 4295u + 32768u) >> 16))
        << us;
  }
  EXPECT_EQ(dt_q16_from_us(20000), 1311);
}

}  // namespace
