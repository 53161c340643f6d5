// CRC-16/CCITT-FALSE (a.k.a. CRC-16/IBM-3740): poly 0x1021, init 0xFFFF,
// no reflection, no final XOR. Check value: crc16("123456789") == 0x29B1.
//
// Bitwise, no table (a 512-byte table would cost SRAM on the AVR). Estimated
// ~100 cycles a byte on the ATmega2560: an 80-byte telemetry frame is ~8,000
// cycles, 0.5 ms at 16 MHz, 2.5 % of a 20 ms tick.
#pragma once

#include <stdint.h>
#include <string.h>  // size_t

namespace htetro {
namespace link {

constexpr uint16_t kCrcInit = 0xFFFFu;

/// Folds one byte into a running CRC.
inline uint16_t crc16_update(uint16_t crc, uint8_t byte) {
  crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(byte) << 8));
  for (uint8_t i = 0; i < 8; ++i) {
    crc = (crc & 0x8000u) ? static_cast<uint16_t>((crc << 1) ^ 0x1021u) : static_cast<uint16_t>(crc << 1);
  }
  return crc;
}

/// CRC of n bytes from the initial value 0xFFFF.
inline uint16_t crc16(const uint8_t* data, size_t n) {
  uint16_t crc = kCrcInit;
  for (size_t i = 0; i < n; ++i) crc = crc16_update(crc, data[i]);
  return crc;
}

}  // namespace link
}  // namespace htetro
