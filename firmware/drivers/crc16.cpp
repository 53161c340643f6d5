#include "drivers/crc16.hpp"

namespace htetro {
namespace fw {

uint16_t crc16_update(uint16_t crc, const uint8_t* data, uint16_t n) {
  for (uint16_t i = 0; i < n; ++i) {
    crc = static_cast<uint16_t>(crc ^ (static_cast<uint16_t>(data[i]) << 8));
    for (uint8_t b = 0; b < 8; ++b) {
      crc = (crc & 0x8000u) ? static_cast<uint16_t>((crc << 1) ^ 0x1021u) : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

}  // namespace fw
}  // namespace htetro
