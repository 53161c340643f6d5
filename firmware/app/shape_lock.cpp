#include "app/shape_lock.hpp"

namespace htetro {
namespace fw {

void ShapeLock::reset(uint8_t boot_magnets) {
  state_ = LockState::Unlocked;
  magnets_ = boot_magnets;
}

void ShapeLock::release() {
  state_ = LockState::Unlocked;
  magnets_ = 0;
}

void ShapeLock::confirm(Shape s, uint32_t now_us) {
  state_ = LockState::Confirming;
  shape_ = s;
  named_ = true;
  lattice_ = hinge_angles_deg(s);
  magnets_ = 0;
  since_us_ = now_us;
}

void ShapeLock::adopt(const HingeAnglesDeg& h, bool named, Shape s, uint8_t required, uint8_t magnets) {
  state_ = LockState::Locked;
  lattice_ = h;
  named_ = named;
  shape_ = s;
  required_ = required;
  magnets_ = magnets;
}

LockEvent ShapeLock::update(uint8_t switches_closed, uint32_t now_us, const LockTable& table,
                            uint32_t timeout_us, uint8_t opened_since) {
  const LockEntry& e = table.shape[static_cast<uint8_t>(shape_)];
  switch (state_) {
    case LockState::Confirming:
      if ((switches_closed & e.switches) == e.switches) {
        state_ = LockState::Locked;
        required_ = e.switches;
        magnets_ = e.magnets;
        return LockEvent::Locked;
      }
      if (now_us - since_us_ > timeout_us) {
        state_ = LockState::Unlocked;
        magnets_ = 0;
        return LockEvent::Timeout;
      }
      return LockEvent::None;
    case LockState::Locked:
      if ((switches_closed & required_) != required_ || (opened_since & required_) != 0) {
        state_ = LockState::Lost;
        return LockEvent::Lost;
      }
      return LockEvent::None;
    case LockState::Unlocked:
    case LockState::Lost:
    case LockState::Moving:
      return LockEvent::None;
  }
  return LockEvent::None;
}

}  // namespace fw
}  // namespace htetro
