#include "drivers/calibration.hpp"

#include "drivers/crc16.hpp"
#include "htetro/scalar_math.hpp"

namespace htetro {
namespace fw {

CalibrationTable identity_calibration() {
  CalibrationTable t;
  for (uint8_t m = 0; m < 4; ++m) {
    t.module[m].offset = 0;
    for (uint8_t k = 0; k < kCalPoints; ++k) t.module[m].correction[k] = 0;
  }
  return t;
}

static void put16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
static uint16_t get16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }

void encode_calibration(const CalibrationTable& t, uint8_t* image) {
  put16(image, kCalMagic);
  image[2] = kCalVersion;
  image[3] = 4;
  uint8_t* p = image + 4;
  for (uint8_t m = 0; m < 4; ++m) {
    put16(p, static_cast<uint16_t>(t.module[m].offset));
    p += 2;
    for (uint8_t k = 0; k < kCalPoints; ++k) {
      put16(p, static_cast<uint16_t>(t.module[m].correction[k]));
      p += 2;
    }
  }
  put16(p, crc16_update(kCrcCcittFalseInit, image, kCalImageSize - 2));
}

CalStatus decode_calibration(const uint8_t* image, CalibrationTable* t) {
  if (get16(image) != kCalMagic) return CalStatus::BadMagic;
  if (image[2] != kCalVersion || image[3] != 4) return CalStatus::BadVersion;
  if (get16(image + kCalImageSize - 2) != crc16_update(kCrcCcittFalseInit, image, kCalImageSize - 2)) {
    return CalStatus::BadChecksum;
  }
  const uint8_t* p = image + 4;
  for (uint8_t m = 0; m < 4; ++m) {
    t->module[m].offset = static_cast<int16_t>(get16(p));
    p += 2;
    for (uint8_t k = 0; k < kCalPoints; ++k) {
      t->module[m].correction[k] = static_cast<int16_t>(get16(p));
      p += 2;
    }
  }
  return CalStatus::Ok;
}

CalStatus load_calibration(hal::Storage& s, CalibrationTable* t) {
  uint8_t image[kCalImageSize];
  if (!s.read(kCalEepromAddress, image, kCalImageSize)) return CalStatus::StorageError;
  return decode_calibration(image, t);
}

CalStatus store_calibration(hal::Storage& s, const CalibrationTable& t) {
  uint8_t image[kCalImageSize];
  encode_calibration(t, image);
  if (!s.write(kCalEepromAddress, image, kCalImageSize)) return CalStatus::StorageError;
  uint8_t back[kCalImageSize];
  if (!s.read(kCalEepromAddress, back, kCalImageSize)) return CalStatus::StorageError;
  CalibrationTable check;
  return decode_calibration(back, &check);
}

float apply_calibration(const ModuleCalibration& c, float raw_rad) {
  const float two_pi = 2.0f * sm::pi<float>();
  float r = sm::wrap_pi(raw_rad);
  if (r < 0.0f) r += two_pi;  // [0, 2 pi)
  const float pos = r * (static_cast<float>(kCalPoints) / two_pi);
  uint8_t i = static_cast<uint8_t>(pos);
  if (i >= kCalPoints) i = kCalPoints - 1;
  const float frac = pos - static_cast<float>(i);
  const uint8_t j = static_cast<uint8_t>((i + 1) % kCalPoints);
  const float corr = static_cast<float>(c.correction[i]) +
                     (static_cast<float>(c.correction[j]) - static_cast<float>(c.correction[i])) * frac;
  return sm::wrap_pi(r - (static_cast<float>(c.offset) + corr) * kCalUnitRad);
}

}  // namespace fw
}  // namespace htetro
