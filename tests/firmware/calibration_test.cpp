#include "drivers/calibration.hpp"

#include <gtest/gtest.h>

#include "fake_hal.hpp"
#include "htetro/scalar_math.hpp"

using namespace htetro::fw;

namespace {

constexpr float kTol = 2e-5f;

CalibrationTable sample_table() {
  CalibrationTable t = identity_calibration();
  for (uint8_t m = 0; m < 4; ++m) {
    t.module[m].offset = static_cast<int16_t>(1000 * (m + 1) - 2500);
    for (uint8_t k = 0; k < kCalPoints; ++k) t.module[m].correction[k] = static_cast<int16_t>(k * 10 - 80 + m);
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
    for (uint8_t k = 0; k < kCalPoints; ++k) EXPECT_EQ(back.module[m].correction[k], t.module[m].correction[k]);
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
  EXPECT_NEAR(apply_calibration(c, 2.0f * htetro::sm::pi<float>() - 0.5f * step), -0.5f * step - 0.005f, kTol);
}
