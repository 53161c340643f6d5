#include "drivers/calibration.hpp"

#include "drivers/crc16.hpp"
#include "htetro/fixed/fixed_math.hpp"  // mul16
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
static uint16_t get16(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (p[1] << 8));
}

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

uint8_t calibration_counts_bits(uint32_t counts_per_turn) {
  // A power of two in [2^8, 2^16]: one bit set, found by single-bit shifts
  // from 2^8 (a variable 32-bit shift is a loop on the AVR; this runs every tick).
  if (counts_per_turn < (1UL << 8) || counts_per_turn > (1UL << 16) ||
      (counts_per_turn & (counts_per_turn - 1u)) != 0) {
    return 0;
  }
  uint8_t b = 8;
  for (uint32_t c = counts_per_turn >> 8; c > 1u; c >>= 1) ++b;
  return b;
}

namespace {
// Internal unit: 1e-4 rad / 16 (6.25e-6 rad), in int32.
constexpr int32_t kFine = 16;
constexpr int32_t kTwoPiFine = 1005310;  // 2 pi [fine units], rounded
constexpr int32_t kPiFine = 502655;      // pi [fine units], rounded

/// apply_calibration_counts on the counts scaled to 16 bits (c16 = counts x
/// 2^(16 - counts_bits)): one body for every encoder width, every shift by a
/// constant (the AVR has no barrel shifter; variable shifts are loops).
/// Equal bit for bit to the per-width form it replaced (nine template copies,
/// 3.5 KB of flash): the table index c16 >> 12 is counts >> (bits - 4), and the
/// interpolation d frac / 2^(bits - 8), rounded half up, is
/// (d frac16 + 2^7) >> 8 with frac16 = frac x 2^(16 - bits), exactly: the
/// scaled sum floors to the same integer, and at 8 bits (no rounding) the
/// added 2^7 stays below 2^8.
int16_t apply_counts16(const ModuleCalibration& c, uint16_t c16) {
  // Raw angle: c16 x 2 pi / 2^16 in fine units, i.e. c16 x 15.3398079, as
  // c16 x 15 + c16 x 22270 / 2^16 (error < 0.9 fine unit; a single per-count
  // factor rounded to an integer would be off by up to 2.4e-6 relative, 2.5
  // units over a turn). The products by inline 16 x 16 multiplies
  // (fixed::mul16; the plain expressions are libgcc's __muluhisi3 calls on
  // the AVR, three a module); the same exact values.
  const int32_t raw =
      static_cast<int32_t>(fixed::mul16(c16, 15u) + ((fixed::mul16(c16, 22270u) + 32768u) >> 16));
  // Correction: linear between the two neighbouring points (periodic);
  // kCalPoints = 16 = 2^4, so the index is the top four bits.
  const uint8_t i = static_cast<uint8_t>(static_cast<uint8_t>(c16 >> 8) >> 4);
  const uint8_t j = static_cast<uint8_t>((i + 1) & (kCalPoints - 1));
  const uint16_t frac16 = static_cast<uint16_t>(c16 & 0x0FFFu);  // of 2^12
  const int32_t d = static_cast<int32_t>(c.correction[j]) - c.correction[i];
  // d * frac16 / 2^12 in fine units = d * frac16 / 2^8, rounded half up
  // (|d| < 2^16, frac16 < 2^12: |d| * frac16 by mul16, then the sign).
  const uint32_t d_frac_mag = fixed::mul16(static_cast<uint16_t>(d < 0 ? -d : d), frac16);
  const int32_t d_frac = d < 0 ? -static_cast<int32_t>(d_frac_mag) : static_cast<int32_t>(d_frac_mag);
  const int32_t corr = static_cast<int32_t>(c.correction[i]) * kFine + ((d_frac + 128) >> 8);
  int32_t b = raw - static_cast<int32_t>(c.offset) * kFine - corr;
  // raw in [0, 2 pi), offset and correction within +-3.28 rad: at most two turns.
  while (b > kPiFine) b -= kTwoPiFine;
  while (b <= -kPiFine) b += kTwoPiFine;
  // To 1e-4 rad, rounded (half up: the shift floors).
  return static_cast<int16_t>((b + kFine / 2) >> 4);
}
}  // namespace

int16_t apply_calibration_counts(const ModuleCalibration& c, uint16_t counts, uint8_t counts_bits) {
  // Counts to 16 bits by a constant shift per width (a variable shift is a loop).
  uint16_t c16;
  switch (counts_bits) {
    case 8:
      c16 = static_cast<uint16_t>(counts << 8);
      break;
    case 9:
      c16 = static_cast<uint16_t>(counts << 7);
      break;
    case 10:
      c16 = static_cast<uint16_t>(counts << 6);
      break;
    case 11:
      c16 = static_cast<uint16_t>(counts << 5);
      break;
    case 12:
      c16 = static_cast<uint16_t>(counts << 4);  // AMT20x
      break;
    case 13:
      c16 = static_cast<uint16_t>(counts << 3);
      break;
    case 14:
      c16 = static_cast<uint16_t>(counts << 2);  // AS5048A
      break;
    case 15:
      c16 = static_cast<uint16_t>(counts << 1);
      break;
    default:
      c16 = counts;
      break;
  }
  return apply_counts16(c, c16);
}

}  // namespace fw
}  // namespace htetro
