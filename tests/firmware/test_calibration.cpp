#include <gtest/gtest.h>

#include <cmath>

#include "drivers/calibration.hpp"
#include "fake_hal.hpp"
#include "htetro/scalar_math.hpp"

using namespace htetro::fw;

namespace {

constexpr float kTol = 2e-5f;

CalibrationTable sample_table() {
  CalibrationTable t = identity_calibration();
  for (uint8_t m = 0; m < 4; ++m) {
    t.module[m].offset = static_cast<int16_t>(1000 * (m + 1) - 2500);
    for (uint8_t k = 0; k < kCalPoints; ++k)
      t.module[m].correction[k] = static_cast<int16_t>(k * 10 - 80 + m);
  }
  return t;
}

}  // namespace

TEST(Calibration, RoundTripThroughTheImage) {
  uint8_t image[kCalImageSize];
  const CalibrationTable t = sample_table();
  encode_calibration(t, image);
  EXPECT_EQ(image[0], 0x54);
  EXPECT_EQ(image[1], 0x48);
  CalibrationTable back = identity_calibration();
  ASSERT_EQ(decode_calibration(image, &back), CalStatus::Ok);
  for (uint8_t m = 0; m < 4; ++m) {
    EXPECT_EQ(back.module[m].offset, t.module[m].offset);
    for (uint8_t k = 0; k < kCalPoints; ++k)
      EXPECT_EQ(back.module[m].correction[k], t.module[m].correction[k]);
  }
}

TEST(Calibration, EveryFlippedBitIsDetectedAndTheTableIsNotTouched) {
  uint8_t image[kCalImageSize];
  encode_calibration(sample_table(), image);
  for (uint16_t i = 4; i < kCalImageSize; ++i) {
    for (uint8_t b = 0; b < 8; ++b) {
      image[i] ^= static_cast<uint8_t>(1u << b);
      CalibrationTable out = identity_calibration();
      ASSERT_EQ(decode_calibration(image, &out), CalStatus::BadChecksum) << "byte " << i << " bit " << int(b);
      EXPECT_EQ(out.module[0].offset, 0);
      image[i] ^= static_cast<uint8_t>(1u << b);
    }
  }
}

TEST(Calibration, ErasedEepromIsBadMagic) {
  fake::Storage s;
  CalibrationTable t = sample_table();
  EXPECT_EQ(load_calibration(s, &t), CalStatus::BadMagic);
  EXPECT_EQ(t.module[0].offset, sample_table().module[0].offset);
}

TEST(Calibration, WrongVersionIsReported) {
  uint8_t image[kCalImageSize];
  encode_calibration(sample_table(), image);
  image[2] = 2;
  CalibrationTable t;
  EXPECT_EQ(decode_calibration(image, &t), CalStatus::BadVersion);
}

TEST(Calibration, StoreThenLoad) {
  fake::Storage s;
  ASSERT_EQ(store_calibration(s, sample_table()), CalStatus::Ok);
  CalibrationTable t = identity_calibration();
  ASSERT_EQ(load_calibration(s, &t), CalStatus::Ok);
  EXPECT_EQ(t.module[3].offset, sample_table().module[3].offset);
  s.bytes[kCalEepromAddress + 20] ^= 0x40;
  EXPECT_EQ(load_calibration(s, &t), CalStatus::BadChecksum);
  s.fail = true;
  EXPECT_EQ(store_calibration(s, sample_table()), CalStatus::StorageError);
}

TEST(Calibration, OffsetAndInterpolatedCorrection) {
  ModuleCalibration c = identity_calibration().module[0];
  c.offset = 1000;  // 0.1 rad
  EXPECT_NEAR(apply_calibration(c, 1.0f), 0.9f, kTol);
  EXPECT_NEAR(apply_calibration(c, 0.05f), -0.05f, kTol);  // wraps below zero
  c.offset = 0;
  c.correction[0] = 100;  // 0.01 rad at raw 0
  c.correction[1] = 300;  // 0.03 rad at raw 2 pi / 16
  const float step = 2.0f * htetro::sm::pi<float>() / kCalPoints;
  EXPECT_NEAR(apply_calibration(c, 0.5f * step), 0.5f * step - 0.02f, kTol);
  // periodic: just below 2 pi interpolates between point 15 (0) and point 0.
  c.correction[15] = 0;
  EXPECT_NEAR(apply_calibration(c, 2.0f * htetro::sm::pi<float>() - 0.5f * step), -0.5f * step - 0.005f,
              kTol);
}

// The calibration formula in double: the reference for both paths.
double calibrated_exact(const ModuleCalibration& c, double raw) {
  const double pos = raw * kCalPoints / (2.0 * M_PI);
  const int i = static_cast<int>(pos);
  const double frac = pos - i;
  const int j = (i + 1) % kCalPoints;
  const double corr = c.correction[i] + (c.correction[j] - c.correction[i]) * frac;
  double b = raw - (c.offset + corr) * 1e-4;
  while (b > M_PI) b -= 2.0 * M_PI;
  while (b <= -M_PI) b += 2.0 * M_PI;
  return b;
}

// The integer path the firmware runs every tick agrees with the exact
// formula to its rounding (0.5e-4 rad) plus under 1e-5 rad (two roundings to
// its 6.25e-6 rad internal unit) for every count of a 12-bit and a 14-bit
// encoder, with offsets and
// corrections across their range; the float reference agrees with it too.
TEST(Calibration, IntegerPathMatchesTheExactFormulaForEveryCount) {
  uint32_t x = 99u;
  for (uint8_t bits : {uint8_t{12}, uint8_t{14}}) {
    ASSERT_EQ(calibration_counts_bits(1UL << bits), bits);
    for (int table = 0; table < 6; ++table) {
      ModuleCalibration c;
      x = x * 1664525u + 1013904223u;
      c.offset = static_cast<int16_t>(static_cast<int32_t>(x >> 16) % 32000);
      for (uint8_t k = 0; k < kCalPoints; ++k) {
        x = x * 1664525u + 1013904223u;
        c.correction[k] = static_cast<int16_t>(static_cast<int32_t>(x >> 16) % (table < 3 ? 500 : 30000));
      }
      const uint32_t n = 1UL << bits;
      for (uint32_t counts = 0; counts < n; ++counts) {
        const double raw = static_cast<double>(counts) * 2.0 * M_PI / n;
        const double exact = calibrated_exact(c, raw);
        const int16_t q = apply_calibration_counts(c, static_cast<uint16_t>(counts), bits);
        ASSERT_LE(q, 31416);
        ASSERT_GE(q, -31416);
        double diff = q * 1e-4 - exact;
        if (diff > 3.0) diff -= 2.0 * M_PI;  // the two sides of the +-pi seam
        if (diff < -3.0) diff += 2.0 * M_PI;
        ASSERT_LE(std::fabs(diff), 0.5e-4 + 1e-5)
            << "bits " << int(bits) << " counts " << counts << " table " << table;
        double fdiff = static_cast<double>(apply_calibration(c, static_cast<float>(raw))) - exact;
        if (fdiff > 3.0) fdiff -= 2.0 * M_PI;
        if (fdiff < -3.0) fdiff += 2.0 * M_PI;
        ASSERT_LE(std::fabs(fdiff), 1e-5) << "float reference, counts " << counts;
      }
    }
  }
}

TEST(Calibration, CountsBitsRejectsWhatTheIntegerPathCannotTake) {
  EXPECT_EQ(calibration_counts_bits(4096), 12);
  EXPECT_EQ(calibration_counts_bits(16384), 14);
  EXPECT_EQ(calibration_counts_bits(4000), 0);
  EXPECT_EQ(calibration_counts_bits(128), 0);
  EXPECT_EQ(calibration_counts_bits(1UL << 17), 0);
}

namespace {
/// apply_calibration_counts' integer formula in plain 64-bit arithmetic
/// (fine unit 1e-4 / 16 rad; raw = c16 x 15 + c16 x 22270 / 2^16 rounded;
/// the correction interpolated and rounded half up; wrapped to (-pi, pi]).
int16_t reference_counts(const ModuleCalibration& c, uint32_t counts, int bits) {
  const int64_t c16 = static_cast<int64_t>(counts) << (16 - bits);
  const int64_t raw = c16 * 15 + ((c16 * 22270 + 32768) >> 16);
  const int shift = bits - 4;
  const uint32_t i = counts >> shift, j = (i + 1) & 15u;
  const int64_t frac = counts & ((1u << shift) - 1u);
  const int64_t d = static_cast<int64_t>(c.correction[j]) - c.correction[i];
  const int s = shift - 4;
  const int64_t half = s ? (int64_t{1} << (s - 1)) : 0;
  const int64_t corr = static_cast<int64_t>(c.correction[i]) * 16 + ((d * frac + half) >> s);
  int64_t b = raw - static_cast<int64_t>(c.offset) * 16 - corr;
  while (b > 502655) b -= 1005310;
  while (b <= -502655) b += 1005310;
  return static_cast<int16_t>((b + 8) >> 4);
}
}  // namespace

// Bit for bit (not only within the rounding): the inline 16 x 16 multiplies
// of the AVR path give the exact products for every counts width the integer
// path takes, every count, extreme corrections (neighbours 65,534 apart) too.
TEST(Calibration, IntegerPathEqualsItsFormulaBitForBitForEveryWidth) {
  uint32_t x = 4242u;
  for (int bits = 8; bits <= 16; ++bits) {
    for (int table = 0; table < 3; ++table) {
      ModuleCalibration c;
      x = x * 1664525u + 1013904223u;
      c.offset = static_cast<int16_t>(x >> 16);
      for (uint8_t k = 0; k < kCalPoints; ++k) {
        x = x * 1664525u + 1013904223u;
        c.correction[k] =
            table == 2 ? static_cast<int16_t>((k & 1) ? 32767 : -32767) : static_cast<int16_t>(x >> 16);
      }
      const uint32_t n = 1UL << bits;
      for (uint32_t counts = 0; counts < n; ++counts) {
        ASSERT_EQ(apply_calibration_counts(c, static_cast<uint16_t>(counts), static_cast<uint8_t>(bits)),
                  reference_counts(c, counts, bits))
            << "bits " << bits << " counts " << counts << " table " << table;
      }
    }
  }
}
