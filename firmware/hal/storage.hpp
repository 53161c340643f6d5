// HAL: persistent storage (AVR: the 4 KB EEPROM).
//
// Contract: read/write return false when [addr, addr + n) is out of range.
// write() may block (AVR: 3.4 ms per changed byte) and only rewrites bytes
// that differ; callers keep it out of the control loop's moving state.
#pragma once

#include <stdint.h>

namespace htetro {
namespace fw {
namespace hal {

class Storage {
 public:
  virtual bool read(uint16_t addr, uint8_t* dst, uint16_t n) = 0;
  virtual bool write(uint16_t addr, const uint8_t* src, uint16_t n) = 0;

 protected:
  ~Storage() = default;
};

}  // namespace hal
}  // namespace fw
}  // namespace htetro
