// Steering-encoder calibration: per module an offset plus a nonlinearity
// correction sampled at kCalPoints equally spaced raw angles over one turn
// (linear interpolation, periodic), stored in EEPROM with a checksum.
//
//   beta = wrap_pi(raw - offset - correction(raw))          [rad]
//
// Values are int16 in units of 1e-4 rad (range +-3.2767 rad).
// EEPROM image (little-endian, kImageSize bytes at kEepromAddress):
//   u16 magic 0x4854 ('HT'), u8 version 1, u8 module count 4,
//   4 x (s16 offset, 16 x s16 correction), u16 CRC-16/CCITT-FALSE over all
//   preceding bytes. A bad magic, version or CRC is reported and the
//   image is never used (the table stays identity and motion is refused).
#pragma once

#include <stdint.h>

#include "hal/storage.hpp"

namespace htetro {
namespace fw {

constexpr uint8_t kCalPoints = 16;
constexpr float kCalUnitRad = 1e-4f;

struct ModuleCalibration {
  int16_t offset;                  ///< [1e-4 rad]
  int16_t correction[kCalPoints];  ///< at raw = k * 2 pi / kCalPoints [1e-4 rad]
};

struct CalibrationTable {
  ModuleCalibration module[4];
};

enum class CalStatus : uint8_t { Ok = 0, BadMagic = 1, BadVersion = 2, BadChecksum = 3, StorageError = 4 };

constexpr uint16_t kCalMagic = 0x4854;
constexpr uint8_t kCalVersion = 1;
constexpr uint16_t kCalImageSize = 4 + 4 * 2 * (1 + kCalPoints) + 2;  // 142
constexpr uint16_t kCalEepromAddress = 0x0010;

/// The identity table (all zero).
CalibrationTable identity_calibration();

/// Serialises t into image[kCalImageSize] with magic, version and CRC.
void encode_calibration(const CalibrationTable& t, uint8_t* image);
/// Checks and parses image[kCalImageSize]; *t is written only on Ok.
CalStatus decode_calibration(const uint8_t* image, CalibrationTable* t);

CalStatus load_calibration(hal::Storage& s, CalibrationTable* t);
CalStatus store_calibration(hal::Storage& s, const CalibrationTable& t);

/// Calibrated steering angle in (-pi, pi] from the raw angle [rad].
/// The float reference of apply_calibration_counts.
float apply_calibration(const ModuleCalibration& c, float raw_rad);

/// log2 of an encoder's counts per turn when it is a power of two from 2^8
/// to 2^16 (the integer path's domain), else 0.
uint8_t calibration_counts_bits(uint32_t counts_per_turn);

/// The same calibration in integers (no float, no division; the firmware's
/// per-tick path): raw counts 0 .. 2^counts_bits - 1 of one turn ->
/// calibrated angle in (-pi, pi] [1e-4 rad], rounded to nearest, i.e.
/// within 0.5e-4 rad (+ under 1e-5 rad of fixed-point arithmetic) of apply_calibration's
/// result for the same raw angle. counts_bits from calibration_counts_bits
/// (8 .. 16).
int16_t apply_calibration_counts(const ModuleCalibration& c, uint16_t counts, uint8_t counts_bits);

}  // namespace fw
}  // namespace htetro
