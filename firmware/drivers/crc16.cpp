#include "drivers/crc16.hpp"

#include "htetro/link/crc16.hpp"

namespace htetro {
namespace fw {

// One bit loop for every CRC-16 in the project (polynomial 0x1021, MSB
// first): the host link's, with the caller's initial value.
uint16_t crc16_update(uint16_t crc, const uint8_t* data, uint16_t n) {
  for (uint16_t i = 0; i < n; ++i) crc = link::crc16_update(crc, data[i]);
  return crc;
}

}  // namespace fw
}  // namespace htetro
