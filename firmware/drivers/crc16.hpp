// CRC-16 with polynomial 0x1021, MSB first, no final XOR: the project's one
// table-driven implementation, htetro::link::crc16_update (shared with the
// host link; its 512-byte table is in flash on the AVR).
//   init 0x0000: CRC-16/XMODEM, the RoboClaw packet CRC ("123456789" -> 0x31C3);
//   init 0xFFFF: CRC-16/CCITT-FALSE, the calibration image checksum
//                ("123456789" -> 0x29B1; an erased EEPROM does not pass).
#pragma once

#include <stdint.h>

#include "htetro/link/crc16.hpp"

namespace htetro {
namespace fw {

constexpr uint16_t kCrcXmodemInit = 0x0000;
constexpr uint16_t kCrcCcittFalseInit = 0xFFFF;

/// Continues crc over n bytes.
inline uint16_t crc16_update(uint16_t crc, const uint8_t* data, uint16_t n) {
  return link::crc16_update(crc, data, static_cast<size_t>(n));
}

inline uint16_t crc16_xmodem(const uint8_t* data, uint16_t n) {
  return crc16_update(kCrcXmodemInit, data, n);
}

}  // namespace fw
}  // namespace htetro
