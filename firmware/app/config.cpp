#include "app/config.hpp"

namespace htetro {
namespace fw {

LockTable default_lock_table() {
  LockTable t;
  for (uint8_t s = 0; s < kShapeCount; ++s) {
    const HingeAnglesDeg h = hinge_angles_deg(static_cast<Shape>(s));
    uint8_t m = 0;
    m |= (h.h[0] == 0) ? 0x01 : 0x02;                                             // block 1
    m |= (h.h[1] == 0) ? 0x04 : ((h.h[1] == 90 || h.h[1] == -90) ? 0x08 : 0x10);  // block 3
    m |= (h.h[2] == 0) ? 0x20 : 0x40;                                             // block 4
    t.shape[s].magnets = m;
    t.shape[s].switches = m;
  }
  return t;
}

}  // namespace fw
}  // namespace htetro
