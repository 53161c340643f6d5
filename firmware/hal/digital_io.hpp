// HAL: the electromagnets (outputs) and the limit switches (inputs) of the
// shape lock. Seven of each (paper: two on block 1, three on block 3, two on
// block 4); index k of a mask is magnet/switch k (docs/firmware.md).
#pragma once

#include <stdint.h>

namespace htetro {
namespace fw {
namespace hal {

constexpr uint8_t kLockPointCount = 7;
constexpr uint8_t kLockPointMask = 0x7F;

class MagnetBank {
 public:
  /// Energises magnet k when bit k is set, releases it otherwise.
  virtual void set_mask(uint8_t mask) = 0;

 protected:
  ~MagnetBank() = default;
};

class SwitchBank {
 public:
  /// Raw (not debounced) state: bit k set when switch k is closed.
  virtual uint8_t read_closed_mask() = 0;

 protected:
  ~SwitchBank() = default;
};

}  // namespace hal
}  // namespace fw
}  // namespace htetro
