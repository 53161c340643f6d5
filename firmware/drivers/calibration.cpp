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

/// apply_calibration_counts for a compile-time counts_bits: every shift by a
/// constant (the AVR has no barrel shifter; variable shifts are loops).
template <uint8_t kBits>
int16_t apply_counts(const ModuleCalibration& c, uint16_t counts) {
  static_assert(kBits >= 8 && kBits <= 16, "counts bits 8..16");
  // Raw angle: counts scaled to 16 bits (c16 < 2^16) x 2 pi / 2^16 in fine
  // units, i.e. c16 x 15.3398079, as c16 x 15 + c16 x 22270 / 2^16 (error
  // < 0.9 fine unit; a single per-count factor rounded to an integer would
  // be off by up to 2.4e-6 relative, 2.5 units over a turn).
  constexpr uint8_t kIdxShift = kBits - 4;  // kCalPoints = 16 = 2^4
  // The products by inline 16 x 16 multiplies (fixed::mul16; the plain
  // expressions are libgcc's __muluhisi3 calls on the AVR, three a module);
  // the same exact values.
  const uint16_t c16 = static_cast<uint16_t>(static_cast<uint32_t>(counts) << (16 - kBits));
  const int32_t raw =
      static_cast<int32_t>(fixed::mul16(c16, 15u) + ((fixed::mul16(c16, 22270u) + 32768u) >> 16));
  // Correction: linear between the two neighbouring points (periodic).
  const uint8_t i = static_cast<uint8_t>(counts >> kIdxShift);
  const uint8_t j = static_cast<uint8_t>((i + 1) & (kCalPoints - 1));
  const int32_t frac = static_cast<int32_t>(counts & ((1u << kIdxShift) - 1u));  // of 2^kIdxShift
  const int32_t d = static_cast<int32_t>(c.correction[j]) - c.correction[i];
  // d * frac / 2^kIdxShift in fine units = d * frac / 2^(kIdxShift - 4), rounded
  // (|d| < 2^16, frac < 2^12: |d| * frac by mul16, then the sign).
  constexpr uint8_t kS = kIdxShift - 4;
  constexpr int32_t kHalf = kS ? static_cast<int32_t>(static_cast<int32_t>(1) << ((kS - 1) & 31)) : 0;
  const uint32_t d_frac_mag =
      fixed::mul16(static_cast<uint16_t>(d < 0 ? -d : d), static_cast<uint16_t>(frac));
  const int32_t d_frac = d < 0 ? -static_cast<int32_t>(d_frac_mag) : static_cast<int32_t>(d_frac_mag);
  const int32_t corr = static_cast<int32_t>(c.correction[i]) * kFine + ((d_frac + kHalf) >> kS);
  int32_t b = raw - static_cast<int32_t>(c.offset) * kFine - corr;
  // raw in [0, 2 pi), offset and correction within +-3.28 rad: at most two turns.
  while (b > kPiFine) b -= kTwoPiFine;
  while (b <= -kPiFine) b += kTwoPiFine;
  // To 1e-4 rad, rounded (half up: the shift floors).
  return static_cast<int16_t>((b + kFine / 2) >> 4);
}
}  // namespace

int16_t apply_calibration_counts(const ModuleCalibration& c, uint16_t counts, uint8_t counts_bits) {
  switch (counts_bits) {
    case 8:
      return apply_counts<8>(c, counts);
    case 9:
      return apply_counts<9>(c, counts);
    case 10:
      return apply_counts<10>(c, counts);
    case 11:
      return apply_counts<11>(c, counts);
    case 12:
      return apply_counts<12>(c, counts);  // AMT20x
    case 13:
      return apply_counts<13>(c, counts);
    case 14:
      return apply_counts<14>(c, counts);  // AS5048A
    case 15:
      return apply_counts<15>(c, counts);
    default:
      return apply_counts<16>(c, counts);
  }
}

}  // namespace fw
}  // namespace htetro
